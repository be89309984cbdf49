#pragma once
// The one pair kernel: turns one pair's geometry (separation, relative velocity, rest length, mean lambda,
// damping coefficient) into the central force, damping power and, on request, energy. The mirror wall, the
// diagnostics and the static lattice sums call this; the per-step force pass (force_pass.hpp pair_pass, and its
// AVX-512 twin in simd_kernels.cpp) writes the same operations in the same order as straight-line code (selects
// instead of this function's early return): a change of the pair arithmetic goes into both.
#include "dem/bond_law.hpp"

#include <cmath>

namespace shockdem::dem::detail {

struct PairResult {
    double f_over_r = 0.0;  // total central force / l [N/m]: force on j = f_over_r * (dx, dy), on i the opposite
    double F = 0.0;         // total central force [N], positive = repulsive (only if Damped or Energy)
    double power = 0.0;     // damping power c v_n^2 [W]
    double energy = 0.0;    // pair potential energy h l0^2 Phi(s) [J] (only if Energy)
    double l = 0.0;         // pair length [m] (only if Damped or Energy)
    bool active = false;    // false: a contact out of touch (no force)
};

// dx, dy: x_j - x_i (minimum image); dvx, dvy: v_j - v_i; l0 = r_i + r_j; c: damping coefficient [N s/m];
// inv_l0sq: 1 / l0^2 if precomputed (elements of one radius), else 0.
template <bool CompressionOnly, bool Damped, bool Energy, class Law>
inline PairResult pair_interaction(const Law& law, double h, double dx, double dy, double dvx, double dvy, double l0,
                                   double lam, double c, double inv_l0sq = 0.0) {
    // F / l = h psi(q) with q = (l / l0)^2 and psi(q) = phi(s)/s (bond_law.hpp): no square root on the
    // undamped force path; the damping velocity and the energy need l itself.
    PairResult out;
    const double r2 = dx * dx + dy * dy;
    const double l0sq = l0 * l0;
    if constexpr (CompressionOnly) {
        if (r2 >= l0sq) return out;
    }
    const double q = inv_l0sq > 0.0 ? r2 * inv_l0sq : r2 / l0sq;  // inv_l0sq: 1/l0^2 when the caller has it
    double f_over_r = h * law.psi(q, lam);
    if constexpr (Damped || Energy) {
        const double l = std::sqrt(r2);
        out.l = l;
        if constexpr (Damped) {
            const double inv_l = 1.0 / l;
            const double vn = (dvx * dx + dvy * dy) * inv_l;  // > 0 separating
            f_over_r -= c * vn * inv_l;
            out.power = c * vn * vn;
        }
        if constexpr (Energy) out.energy = h * l0sq * law.energy(l / l0, lam);
        out.F = f_over_r * l;
    }
    out.f_over_r = f_over_r;
    out.active = true;
    return out;
}

} // namespace shockdem::dem::detail
