#pragma once
// The force evaluation in two passes, so that its result is bit-identical for any number of threads:
//   1. pair pass (parallel over pairs): each pair's force g = (F/l) (dx, dy) on its second element (the first
//      gets -g), its damping power and its heat flow go into per-pair arrays; no pair writes to a particle.
//   2. gather (parallel over particles): each particle sums its own pairs in a fixed order: bonds where it is
//      first (contiguous, bonds are sorted by i), bonds where it is second (incidence.hpp), then the same for
//      contacts. Every sum has one order whatever the thread count; 1 thread runs the same two passes.
// The pair pass is straight-line code per pair: the y minimum image is two selects (no `periodic` branch: a
// box that is not periodic has L = 0 and halfL = inf), compression-only contacts compute their force and select
// zero out of touch, and the default law's table lookup is branch-free (ForceTable::psi).
// The loops are orphaned `omp for` directives: called inside a `#pragma omp parallel` region they share the work;
// called outside one they run serially. The pair passes do not wait for each other (`nowait`): the caller puts
// one `omp barrier` between them and the gather.
#include "dem/incidence.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace shockdem::dem::detail {

struct PairPassState {  // what the pair pass reads, per particle
    const double *x, *y, *vx, *vy, *radius, *lambda, *mass, *temperature;
    double L, halfL;  // y period and half of it; (0, inf) when y is not periodic
    double h;         // element thickness [m]
};

struct PairPassOut {  // per-pair results; power / heat only with damping / conduction
    double* g;      // interleaved (gx, gy): the force on the pair's second element [N]
    double* power;  // damping power c v_n^2 [W]
    double* heat;   // heat flow into the FIRST element from the second [W]
};

// Psi: psi(q, lam_i, lam_j) -> F / (h l) of the law (the caller picks the law and the lambda rule).
// l0_u > 0: every element has radius l0_u / 2 (no load, and 1 / l0^2 = inv_l0sq_u, no division).
// damping: per-pair coefficients (bonds); nullptr: c = cfac sqrt(m_ij) from the masses (contacts).
template <bool CompressionOnly, bool Damped, bool Heat, class Psi>
void pair_pass(std::size_t npairs, const std::uint32_t* I, const std::uint32_t* J, const double* damping, double cfac,
               double l0_u, double inv_l0sq_u, double conductance, const Psi& psi, const PairPassState& state,
               PairPassOut out) {
    // Local copies: the stores into out.g cannot alias them, so they stay in registers across the loop.
    const PairPassState s = state;
    const bool uniform = l0_u > 0.0;
    const long np = static_cast<long>(npairs);
    // nowait: the bond and contact passes are independent; the caller's barrier precedes the gather.
#pragma omp for schedule(static) nowait
    for (long e = 0; e < np; ++e) {
        const std::uint32_t i = I[e], j = J[e];
        const double dx = s.x[j] - s.x[i];
        double dy = s.y[j] - s.y[i];
        dy -= dy > s.halfL ? s.L : 0.0;
        dy += dy < -s.halfL ? s.L : 0.0;
        const double r2 = dx * dx + dy * dy;
        const double l0 = uniform ? l0_u : s.radius[i] + s.radius[j];
        const double l0sq = l0 * l0;
        const double q = uniform ? r2 * inv_l0sq_u : r2 / l0sq;
        double f_over_r = s.h * psi(q, i, j);
        double power = 0.0;
        if constexpr (Damped) {
            double c;
            if constexpr (CompressionOnly) {
                const double mi = s.mass[i], mj = s.mass[j];
                c = cfac * std::sqrt(mi * mj / (mi + mj));
            } else {
                c = damping[e];
            }
            const double inv_l = 1.0 / std::sqrt(r2);
            const double vn = ((s.vx[j] - s.vx[i]) * dx + (s.vy[j] - s.vy[i]) * dy) * inv_l;  // > 0 separating
            f_over_r -= c * vn * inv_l;
            power = c * vn * vn;
        }
        double heat = 0.0;
        if constexpr (Heat) heat = conductance * (s.temperature[j] - s.temperature[i]);
        if constexpr (CompressionOnly) {
            // out of touch: no force, no dissipation, no conduction
            const bool touching = r2 < l0sq;
            f_over_r = touching ? f_over_r : 0.0;
            power = touching ? power : 0.0;
            heat = touching ? heat : 0.0;
        }
        out.g[2 * e] = f_over_r * dx;
        out.g[2 * e + 1] = f_over_r * dy;
        if constexpr (Damped) out.power[e] = power;
        if constexpr (Heat) out.heat[e] = heat;
    }
}

struct PairSet {  // one pair list as the gather sees it
    const std::uint32_t* start;  // CSR offsets by first element
    const Incidence* second;     // pairs by second element
    PairPassOut r;
    std::size_t size;            // number of pairs
};

struct GatherOut {
    double *fx, *fy, *power, *heat;  // per particle: force, damping power (half of each pair's), heat inflow
};

// One pair list's arrays as plain pointers, so the gather's inner loops load nothing but the data.
struct GatherSet {
    const std::uint32_t *first, *second_start, *second;
    const double *g, *power, *heat;
    explicit GatherSet(const PairSet& ps)
        : first(ps.start), second_start(ps.second->start.data()), second(ps.second->pair.data()), g(ps.r.g),
          power(ps.r.power), heat(ps.r.heat) {}
};

// (fx, fy) as one SSE2 register: a pair's force is one 16-byte load and one packed add or subtract, lane by
// lane the same IEEE operations as two scalar ones (so the same bits). GCC / Clang vector extension.
typedef double Vec2 __attribute__((vector_size(16)));
inline Vec2 load2(const double* p) {
    Vec2 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}

// Sums one particle's pairs of one set, i side then j side (fixed order).
template <bool Damped, bool Heat>
inline void gather_set(std::size_t p, const GatherSet& s, Vec2& f, double& pw, double& hq) {
    for (std::uint32_t e = s.first[p], end = s.first[p + 1]; e < end; ++e) {
        f -= load2(s.g + 2 * e);
        if constexpr (Damped) pw += 0.5 * s.power[e];
        if constexpr (Heat) hq += s.heat[e];
    }
    for (std::uint32_t k = s.second_start[p], end = s.second_start[p + 1]; k < end; ++k) {
        const std::uint32_t e = s.second[k];
        f += load2(s.g + 2 * e);
        if constexpr (Damped) pw += 0.5 * s.power[e];
        if constexpr (Heat) hq -= s.heat[e];
    }
}

// Writes every particle's force (and power / heat when enabled): bonds, then contacts.
template <bool Damped, bool Heat, bool Contacts>
void gather_loop(std::size_t n, const GatherSet& b, const GatherSet& c, GatherOut out) {
    const long nn = static_cast<long>(n);
#pragma omp for schedule(static)
    for (long pi = 0; pi < nn; ++pi) {
        const std::size_t p = static_cast<std::size_t>(pi);
        Vec2 f = {0.0, 0.0};
        double pw = 0.0, hq = 0.0;
        gather_set<Damped, Heat>(p, b, f, pw, hq);
        if constexpr (Contacts) gather_set<Damped, Heat>(p, c, f, pw, hq);
        out.fx[p] = f[0];
        out.fy[p] = f[1];
        if constexpr (Damped) out.power[p] = pw;
        if constexpr (Heat) out.heat[p] = hq;
    }
}

template <bool Damped, bool Heat>
void gather(std::size_t n, const PairSet& bonds, const PairSet& contacts, GatherOut out) {
    // Without contacts (a lattice before impact) the second set is skipped: the sums are the same.
    const GatherSet b(bonds), c(contacts);
    if (contacts.size > 0) gather_loop<Damped, Heat, true>(n, b, c, out);
    else gather_loop<Damped, Heat, false>(n, b, c, out);
}

} // namespace shockdem::dem::detail
