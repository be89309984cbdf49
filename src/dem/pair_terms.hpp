#pragma once
// One pair's interaction as a sum of terms, each a small value class (as LAMMPS GRANULAR's sub-models: normal force,
// damping, heat), and the one scalar kernel that combines them, evaluate_pair(). Every scalar path evaluates a pair
// through it: the force pass (force_pass.hpp), the mirror wall, the diagnostics (virial stress, energy) and the
// lattice sums. The AVX-512 bond pass (simd_kernels.cpp) restates its operations lane by lane;
// tests/dem/test_simd_kernels.cpp holds the two to the same bits.
//
//   geometry    dx, dy = x_j - x_i (y minimum image), r2 = dx^2 + dy^2, q = r2 / l0^2, l0 = r_i + r_j
//   normal      F / l = h psi(q)                              (the bond law, bond_law.hpp: psi = phi(s) / s)
//   damping     F / l -= c v_n / l, v_n = (v_j - v_i) . (dx, dy) / l > 0 separating; power c v_n^2   (CentralDamping)
//   heat        into i from j: G (T_j - T_i)                                          (FourierConduction)
//   contacts    compression only: out of touch (r2 >= l0^2) the pair exerts, dissipates and conducts nothing
// The force on j is (F / l) (dx, dy), on i the opposite. Absent terms are the empty NoDamping / NoConduction, whose
// `enabled` is false: the kernel and the passes drop their arithmetic and their arrays at compile time.
#include "dem/heat_conduction.hpp"

#include <cmath>

namespace shockdem::dem {

// Central damping c = damping_fraction * 2 sqrt(k0 m_ij) (simulation.hpp): bonds store their c, contacts and the
// mirror wall take it from their masses, c = factor sqrt(m_ij) with factor = damping_fraction * 2 sqrt(k0).
struct CentralDamping {
    static constexpr bool enabled = true;
    double factor = 0.0;  // [sqrt(N s^2 / m) / s]: c of a pair of reduced mass m_ij is factor * sqrt(m_ij)
    double of_masses(double mi, double mj) const { return factor * std::sqrt(mi * mj / (mi + mj)); }
    double against_wall(double m) const { return factor * std::sqrt(0.5 * m); }  // the element and its image, m / 2
};
struct NoDamping {
    static constexpr bool enabled = false;
    double of_masses(double, double) const { return 0.0; }
    double against_wall(double) const { return 0.0; }
};
struct NoConduction {
    static constexpr bool enabled = false;
    double heat_flow(double, double) const { return 0.0; }
};

// What a pair contributes: the force on j is f_over_r (dx, dy); power and heat only with their terms enabled.
struct PairContribution {
    double f_over_r = 0.0;  // [N/m]
    double power = 0.0;     // damping power c v_n^2 [W]
    double heat = 0.0;      // heat flow into the FIRST element from the second [W]
};

// The y minimum image as two selects (no branch: L = 0 and halfL = inf when y is not periodic).
inline double min_image_y(double dy, double L, double halfL) {
    dy -= dy > halfL ? L : 0.0;
    dy += dy < -halfL ? L : 0.0;
    return dy;
}

// One pair. psi: the law's psi at q (the caller evaluates it: the law and the lambda rule are its choice); c: the
// pair's damping coefficient; dvx, dvy = v_j - v_i; Ti, Tj the temperatures. Straight-line code: a contact out of
// touch selects zeros.
template <bool CompressionOnly, class Damping, class Conduction>
inline PairContribution evaluate_pair(const Damping&, const Conduction& conduction, double h, double psi, double dx,
                                      double dy, double r2, double l0sq, double dvx, double dvy, double c, double Ti,
                                      double Tj) {
    PairContribution out;
    double f_over_r = h * psi;
    if constexpr (Damping::enabled) {
        const double inv_l = 1.0 / std::sqrt(r2);
        const double vn = (dvx * dx + dvy * dy) * inv_l;  // > 0 separating
        f_over_r -= c * vn * inv_l;
        out.power = c * vn * vn;
    }
    if constexpr (Conduction::enabled) out.heat = conduction.heat_flow(Ti, Tj);
    if constexpr (CompressionOnly) {
        const bool touching = r2 < l0sq;
        f_over_r = touching ? f_over_r : 0.0;
        out.power = touching ? out.power : 0.0;
        out.heat = touching ? out.heat : 0.0;
    }
    out.f_over_r = f_over_r;
    return out;
}

// One pair of a bond law from its geometry, with its energy h l0^2 Phi(l / l0) (bond_law.hpp): the diagnostics, the
// lattice sums and tests. lam: the pair's lambda; c: its damping coefficient. A contact out of touch has no force,
// power or energy (touching = false).
struct PairEvaluation {
    double f_over_r = 0.0, power = 0.0, energy = 0.0;
    bool touching = true;
};
template <bool CompressionOnly, class Law, class Damping>
inline PairEvaluation evaluate_pair_with_energy(const Law& law, const Damping& damping, double h, double dx, double dy,
                                                double dvx, double dvy, double l0, double lam, double c) {
    PairEvaluation out;
    const double r2 = dx * dx + dy * dy;
    const double l0sq = l0 * l0;
    if (CompressionOnly && !(r2 < l0sq)) {
        out.touching = false;
        return out;
    }
    const PairContribution r =
        evaluate_pair<false>(damping, NoConduction{}, h, law.psi(r2 / l0sq, lam), dx, dy, r2, l0sq, dvx, dvy, c, 0.0, 0.0);
    out.f_over_r = r.f_over_r;
    out.power = r.power;
    out.energy = h * l0sq * law.energy(std::sqrt(r2) / l0, lam);
    return out;
}

} // namespace shockdem::dem
