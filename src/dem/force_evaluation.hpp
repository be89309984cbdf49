#pragma once
// One force evaluation of the DEM: every element's force, damping power and conducted heat from its bonds, contacts
// and the mirror wall (force_pass.hpp: a pair pass, then a gather in a fixed order; the same bits for any thread
// count).
//
// The law, the damping and the conduction are resolved once per evaluation into concrete terms (pair_terms.hpp):
// the default law's unmixed case is one ForceTable lookup (and the AVX-512 bond pass where the CPU has it,
// simd_kernels.hpp); a law mixing phases by lambda takes the pair's mean lambda.
#include "dem/bond_law.hpp"
#include "dem/boundaries.hpp"
#include "dem/box.hpp"
#include "dem/heat_conduction.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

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

    // Writes every element's fx, fy (and dissipated_power, heat_power with their terms).
    void compute(const BondLaw& law, const ForceScene& s, Particles& p);

    const ForceTerms& terms() const { return terms_; }
    // The largest (l / l0)^2 over the bonds of the last compute() per fixed chunk of detail::kQChunk bonds (chunk c:
    // bonds [c kQChunk, (c + 1) kQChunk)): the bond-breaking test's gate and map. Empty before the first compute().
    const std::vector<double>& bond_chunk_max_q() const { return chunk_max_q_; }
    std::size_t memory_bytes() const {
        return heap_bytes(bond_g_, bond_pw_, bond_hq_, contact_g_, contact_pw_, contact_hq_, chunk_max_q_);
    }

private:
    template <class F>
    void with_terms(F&& f) const;

    ForceTerms terms_;
    // Per-pair results of the last evaluation (force_pass.hpp): forces (gx, gy interleaved), damping power and heat
    // flow; not state (every evaluation writes them anew).
    std::vector<double> bond_g_, bond_pw_, bond_hq_, contact_g_, contact_pw_, contact_hq_;
    std::vector<double> chunk_max_q_;  // per chunk of bonds (PairPassOut::chunk_max_q)
    std::vector<const double*> lambda_nodes_;  // the mixed law's node tables for the AVX-512 pass (detail::LambdaStackView)
};

} // namespace shockdem::dem
