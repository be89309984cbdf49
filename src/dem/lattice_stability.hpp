#pragma once
// Linear (phonon) stability of a perfect triangular lattice held in a homogeneous deformation by a central bond
// law. A shocked plateau is such a lattice: if a lattice wave of some wavevector q has omega^2 < 0 there, the
// homogeneous state is not one the lattice can hold, and any perturbation (the impact interface, round-off) grows
// until the plateau breaks up. That is what happens to the study's flyer plate at >= 3000 m/s (docs/mechanics.md,
// "Lattice stability"): in uniaxial strain the +-30 deg bonds carry large compressive forces F, and a compressed
// central bond has a NEGATIVE transverse stiffness -|F|/l, which outgrows the longitudinal stiffness's restoring
// share at V/V0 ~ 0.74 (~ 60 GPa); isotropic compression of the same lattice stays stable (tests/dem).
//
// The dynamical matrix of a one-element (Bravais) lattice with six bonds R_b (deformed, length l_b, rest length
// l0, stretch s = l_b / l0, direction n_b):
//     D(q) = sum_b K_b (1 - cos(q . R_b)),   K_b = k_b n_b n_b^T + t_b (I - n_b n_b^T),
//     k_b = d(F_attr)/dl = -dphi/ds (longitudinal),   t_b = F_attr / l = -phi(s) / s (transverse),
// with the law's repulsive force F = h l0 phi(s) (bond_law.hpp). omega^2 = eig(D) / m. Everything is per unit
// thickness and reference spacing 1 (D in Pa, scale-free like the laws themselves).
#include "dem/bond_law.hpp"

namespace shockdem::dem {

// Which wavevectors a body admits. An infinite lattice: every q in the Brillouin zone. A body periodic in y with
// width W (the flyer plate's 27 um): q_y = 2 pi m / W only (q_x free: the plates are long in x). W is in units of
// the reference spacing (W / d0; 3 for the study's plate).
struct StabilityWavevectors {
    double periodic_width = 0.0;  // 0: infinite lattice
    int samples = 96;             // per reciprocal direction (q_x samples for a periodic width)
};

struct LatticeStability {
    double min_eigenvalue_Pa = 0.0;   // smallest eigenvalue of D(q) over the sampled q
    double relative = 0.0;            // min_eigenvalue over the rest stiffness |dphi/ds(1)| of the parent
    double qx = 0.0, qy = 0.0;        // where (per reference spacing, deformed frame)
    bool stable = true;               // relative >= -1e-9 (round-off of a zero mode is ~1e-15)
};

// Lattice with one bond at angle_deg from x, deformed by F = [[F11, F12], [F21, F22]], all pairs at product
// fraction lambda and rest length rest_scale (as homogeneous_lattice_stress).
LatticeStability homogeneous_lattice_stability(const BondLaw& law, double angle_deg, double F11, double F12, double F21,
                                               double F22, double lambda, double rest_scale,
                                               const StabilityWavevectors& q = {});

// A flyer-plate plateau: the lattice of mixture lambda at V = v_over_v0_parent x V0parent, lateral spacing held at
// the parent's (F = diag(v, 1), rest lengths scaled by rest_radius_ratio), as
// uniaxial_lattice_stress_fixed_parent_width.
LatticeStability plateau_stability(const BondLaw& law, const BondLawMaterial& m, double angle_deg,
                                   double v_over_v0_parent, double lambda, const StabilityWavevectors& q = {});

// The largest V/V0 (parent reference) in [v_lo, 1) at which that plateau is unstable, by bisection on the sign of
// the smallest eigenvalue to `tol` in V/V0: the stability limit of uniaxial compression. Returns 0 if the plateau
// is stable over the whole range (every V/V0 >= v_lo), and requires it to be stable at V/V0 = 1 - 1e-6.
double uniaxial_stability_limit(const BondLaw& law, const BondLawMaterial& m, double angle_deg, double lambda,
                                double v_lo = 0.55, const StabilityWavevectors& q = {}, double tol = 1e-5);

} // namespace shockdem::dem
