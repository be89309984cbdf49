#pragma once
// Plastic relaxation of the lattice's stress through per-bond rest lengths (an option; off by default).
//
// Why: a lattice of central bonds in uniaxial shock strain holds a deviatoric stress a real crystal would relieve by
// flowing, and beyond V/V0 ~ 0.74 that uniaxial state is linearly unstable (docs/mechanics.md, "Lattice stability").
// Here each bond b = (i, j) carries a plastic log-stretch e_b; its rest length is l0_b = (r_i + r_j) exp(e_b)
// (BondList::plastic_strain, rest_factor). A Maxwell / Perzyna rule relaxes e_b at fixed positions once per step.
//
// Per element i (positions at t + dt, rest lengths of the previous step):
//   sigma_i = 1/(h A_i) sum_pairs 1/2 F l n n^T     elastic bond and touching-contact forces (compression positive),
//                                                   A_i = cell_area_i J_i, as the diagnostics (diagnostics.hpp)
//   m_i = (sxx + syy)/2,  s_i = sigma_i - m_i I,  tau_i = sqrt(((sxx - syy)/2)^2 + sxy^2)   (2D max shear stress)
//   f_i = tau_i > k ? 1 - k / tau_i : 0,  k = Y/2   (Tresca in 2D: flow where the max shear exceeds half of Y)
//   D_i = f_i [ s_i + (m_i - p_i) I ] / (2 G t_r)   p_i = the EOS pressure at J_i and lambda_i (element_pressure)
// and per bond, with its current direction n and the mean of its ends' rates,
//   e_b -= dt n^T ((D_i + D_j)/2) n
// so a bond along the most compressive direction gets a SHORTER rest length (it unloads), one across it a longer one.
// G = (sqrt3/4) |phi'(1)| is the small-strain shear modulus of the triangular central-force lattice (Lame mu =
// lambda = sqrt3 k / (4 h), k = h |phi'(1)| the rest bond stiffness; Option A: G = K0/2), t_r the relaxation time:
// a deviator decays as exp(-t / t_r) at small strain.
//
// The mean term (m - p): relaxing the deviator alone does not give the hydrodynamic state. A lattice held in
// uniaxial strain has its bonds at fixed, non-60-degree directions; the deviator vanishes on a one-parameter family
// of rest lengths, and the deviator-only rule lands on one whose pressure is ABOVE the EOS: Option A, iron alpha,
// relaxed at fixed uniaxial strain V/V0 = 0.9 / 0.8 / 0.74: sigma = 22.57 / 65.08 / 109.7 GPa against p_Murnaghan =
// 22.06 / 61.77 / 101.4 (+2.3 / +5.4 / +8.2 %; also measured in tests/dem/test_plastic_relaxation.cpp). The three
// conditions sigma = p(J) I fix the three rest lengths of the homogeneous lattice, so the rule relaxes the whole
// sigma - p(J) I; the mean part acts only while the element flows (f > 0), so an element below the flow stress keeps
// its elastic response. (`mean_to_eos = false` gives the deviator-only rule, for that comparison.)
//
// Energy: a rest-length change at fixed positions changes the pair energy; that change, and what the closing half
// kick gains by using the new force (kick_work(), exact per element; with the ledger's linear estimate hdt v.dF of
// model_work.hpp instead, an undamped 1000 m/s impact with Y = 1 GPa closed to 3.1e-5 of the impact energy, exactly
// to 9.4e-6), is booked so that kinetic + potential + dissipated - piston - model work stays closed. What is left is
// velocity Verlet's own error, which no longer telescopes when the potential changes every step: O(dt^2), 1.25e-2
// (courant 0.1) / 3.0e-3 (0.05) of the impact energy undamped with Y = 0; with the study's damping 0.1 the damping's
// first-order estimate dominates either way (2.3e-4 with and without the option). Each bond's update is applied in two parts, the
// deviatoric one first, then the mean one.
//  - Heat: each element's plastic work of the deviatoric part, V_i s_i:D_i dt = V_i c_i 2 tau_i^2 dt >= 0 (V_i = h A_i),
//    the continuum's sigma:D_p; the Simulation adds it to dissipated_power / dissipated_energy (the damping's path,
//    so the transition coupling heats with it).
//  - Model work (Totals::model_work, as the element model's radius changes): the rest, i.e. the mean part's change of
//    the pair energies (of either sign: it raises the stored energy where the lattice's mean stress is below p(J)),
//    and the difference between the deviatoric part's exact pair-energy change and the heat booked. The exact change
//    is not local heat: d U_b / d e_b = -(2 U_b + F_b l_b) at fixed positions, and split half to each bond's ends it
//    left elements of a transformed 1000 m/s plateau with negative heat, cooled below 0 K (measured at 403-423 ns).
//
// Not stable as a model with Y = 0 (measured, docs/mechanics.md "Plastic relaxation"): behind the transformation
// wave of a 1000 m/s flyer an element-to-element pattern of J grows at a rate ~ 1/t_r (independent of dt) and breaks
// the plateau by 0.5 us; without the mean term, or with Y = 1 GPa, that plateau stays uniform.
//
// Explicit: the deviator decays at rate 1/t_r, the mean mismatch at about (K/G)/t_r = 2/t_r (Option A),
// both times the stiffening of compressed bonds (about 4.5 at V/V0 = 0.7); t_r >= 2 dt is enforced, >= 10 dt advised.
// Determinism: per-pair values in a parallel pass, per-element sums over each element's pairs in PairIndex order,
// per-bond updates from per-element rates: the same bits for any thread count.
#include "dem/bond_law.hpp"
#include "dem/box.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <span>
#include <vector>

namespace shockdem::dem {

struct PlasticParams {
    bool enabled = false;
    double flow_stress = 0.0;       // Y [Pa], >= 0: flow where the max shear stress tau exceeds Y/2
    double relaxation_time = 1e-9;  // t_r [s], >= 2 dt
    bool mean_to_eos = true;        // relax sigma - p(J) I (true) or the deviator alone (false; see above)
};

// The small-strain shear modulus of the triangular lattice of `law` [Pa]: (sqrt3/4) |phi'(1)|.
double lattice_shear_modulus(const BondLaw& law);

class PlasticRelaxation {
public:
    PlasticRelaxation() = default;
    PlasticRelaxation(const PlasticParams& params, double shear_modulus) : params_(params), G_(shear_modulus) {}

    // One update of every bond's plastic strain at fixed positions (velocities at t + dt/2 for the kick term).
    // mixed: the law is evaluated at the pairs' mean lambda (else the parent phase), as the force pass does. J: every
    // element's volume ratio at these positions. heat (sized here): the energy the deviatoric part released per
    // element in this update [J]. Returns the work of the mean part (the change of the pair energies it caused) [J].
    double apply(const BondLaw& law, const BondLawMaterial& material, bool mixed, double h, double dt,
                 const Particles& p, const Box& box, BondList& bonds, const ContactList& contacts,
                 std::span<const double> J, std::vector<double>& heat);

    // After the force evaluation that follows apply() (forces at the new rest lengths, velocities still at t + dt/2):
    // the kinetic energy the closing half kick gains because its force is the new one and not the old,
    // sum_i m/2 (|v + dt/2 F1 / m|^2 - |v + dt/2 (F1 - dF) / m|^2), exactly (dF: apply()'s change of the bond
    // forces). Part of the model work: the balance closes with it as it does without the option. inv_mass: 0 for a
    // driven element.
    double kick_work(const Particles& p, const Box& box, const BondList& bonds, const std::vector<double>& inv_mass,
                     double dt) const;

    const PlasticParams& params() const { return params_; }
    double shear_modulus() const { return G_; }
    // Per element, from the last apply(): the max shear stress tau [Pa] and the mean stress m [Pa] of the virial.
    const std::vector<double>& tau() const { return tau_; }
    const std::vector<double>& mean_stress() const { return mean_; }
    std::size_t memory_bytes() const { return heap_bytes(bw_, cw_, dxx_, dxy_, dmm_, released_, work_, df_, tau_, mean_); }
    // Accumulated since construction (diagnostics, not state): the heat booked, the energy the deviatoric part
    // released from the pair energies, the mean part's work [J].
    double heat_total() const { return heat_total_; }
    double released_total() const { return released_total_; }
    double mean_work_total() const { return mean_work_total_; }

private:
    PlasticParams params_;
    double G_ = 0.0;
    // scratch (not state: every apply() writes them anew)
    std::vector<double> bw_, cw_;                // per bond / contact 1/2 F l n n^T as (xx, yy, xy) triples [N m]
    std::vector<double> dxx_, dxy_, dmm_;        // per element plastic rate: deviatoric (xx = -yy, xy), mean [1/s]
    std::vector<double> released_, work_;        // per bond: pair energy released by the deviatoric part, the mean part's change [J]
    std::vector<double> df_;                     // per bond: the change of F / l in the last apply() [N/m]
    std::vector<double> tau_, mean_;
    double heat_total_ = 0.0, released_total_ = 0.0, mean_work_total_ = 0.0;
};

} // namespace shockdem::dem
