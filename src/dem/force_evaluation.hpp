#pragma once
// One force evaluation of the DEM: every element's force, damping power and conducted heat from its bonds, contacts
// and the mirror wall (force_pass.hpp: a pair pass, then a gather in a fixed order; the same bits for any thread
// count), and on request each element's volume ratio J from the bond pass's own bond vectors (strain.hpp).
//
// The law, the damping and the conduction are resolved once per evaluation into concrete terms (pair_terms.hpp):
// the default law's unmixed case is one ForceTable lookup (and the AVX-512 bond pass where the CPU has it,
// simd_kernels.hpp); a law mixing phases by lambda takes the pair's mean lambda.
//
// recompute() redoes the pairs of some elements after their radius or lambda changed (the element model's update,
// simulation.hpp) and gathers the elements those pairs touch again: the result is bit for bit what compute() gives
// from the changed state, at the cost of the changed pairs only.
#include "dem/bond_law.hpp"
#include "dem/boundaries.hpp"
#include "dem/box.hpp"
#include "dem/heat_conduction.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"
#include "dem/strain.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::dem {

struct ForceTerms {
    double thickness = 0.0;         // h [m]
    double damping_fraction = 0.0;  // of the pair's critical damping (0: no damping term)
    double rest_stiffness = 0.0;    // k0 = h |phi'(1)| of the parent law [N/m] (contacts' and the wall's damping)
    FourierConduction conduction;   // conductance 0: no heat term
};

// The state an evaluation reads besides the particles.
struct ForceScene {
    const Box& box;
    const BondList& bonds;      // with its index (pairs.hpp)
    const ContactList& contacts;
    const WallParams& wall;
    bool mixed = false;           // evaluate the law by the pairs' lambda (else the parent phase)
    double uniform_radius = 0.0;  // > 0: every element has this radius (1 / l0^2 is a constant)
};

class ForceEvaluation {
public:
    ForceEvaluation() = default;
    explicit ForceEvaluation(const ForceTerms& terms) : terms_(terms) {}

    // Writes every element's fx, fy (and dissipated_power, heat_power with their terms). J != nullptr: also each
    // element's volume ratio (resized to the element count).
    void compute(const BondLaw& law, const ForceScene& s, Particles& p, std::vector<double>* J = nullptr);
    // The same result after the elements `changed` (increasing indices) changed radius or lambda since compute(): their
    // pairs are evaluated again and the elements those pairs touch gathered again (J is not redone).
    void recompute(const BondLaw& law, const ForceScene& s, Particles& p, const std::vector<std::uint32_t>& changed);

    const ForceTerms& terms() const { return terms_; }

private:
    template <class F>
    void with_terms(F&& f) const;
    template <class Select>
    void gather_wall(const BondLaw& law, const ForceScene& s, Particles& p, Select&& select);

    ForceTerms terms_;
    // Per-pair results of the last evaluation (force_pass.hpp): forces (gx, gy interleaved), damping power, heat
    // flow and, on request, the bonds' strain products; not state (every evaluation writes them anew).
    std::vector<double> bond_g_, bond_pw_, bond_hq_, bond_strain_, contact_g_, contact_pw_, contact_hq_;
    StrainShape shape_;
    // recompute()'s scratch: the pairs to evaluate again, the elements to gather again.
    std::vector<std::uint32_t> redo_bonds_, redo_contacts_, redo_elements_;
    std::vector<std::uint8_t> mark_;  // all 0 between calls
};

} // namespace shockdem::dem
