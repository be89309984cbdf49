#pragma once
// The force evaluation in two passes, so that its result is bit-identical for any number of threads:
//   1. pair pass (parallel over pairs): each pair's force g = (F/l) (dx, dy) on its second element (the first
//      gets -g), its damping power and its heat flow go into per-pair arrays; no pair writes to an element.
//   2. gather (parallel over elements): each element sums its own pairs in a fixed order: the bonds where it is first
//      (contiguous: bonds are sorted by i), then those where it is second (the leading part of its PairIndex::ends),
//      then its contacts likewise. Every sum has one order whatever the thread count; 1 thread runs the same two
//      passes.
// The pair pass is straight-line code per pair (pair_terms.hpp): the y minimum image is two selects, compression-only
// contacts compute their force and select zero out of touch, and the default law's table lookup is branch-free
// (ForceTable::psi).
// The loops are orphaned `omp for` directives: called inside a `#pragma omp parallel` region they share the work;
// called outside one they run serially. The pair passes do not wait for each other (`nowait`): the caller puts
// one `omp barrier` between them and the gather.
#include "dem/pair_terms.hpp"
#include "dem/pairs.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace shockdem::dem::detail {

struct PairPassState {  // what the pair passes read, per element
    const double *x, *y, *vx, *vy, *radius, *lambda, *mass, *temperature;
    double L, halfL;  // y period and half of it; (0, inf) when y is not periodic
    double h;         // element thickness [m]
};

struct PairPassOut {  // per-pair results; power / heat only with their terms
    double* g;      // interleaved (gx, gy): the force on the pair's second element [N]
    double* power;  // damping power c v_n^2 [W]
    double* heat;   // heat flow into the FIRST element from the second [W]
    // Bonds: the largest q = (l / l0)^2 of each fixed chunk of kQChunk pairs, into chunk_max_q[chunk] (nullptr: not
    // tracked). The bond-breaking test's gate and its map: only the chunks past the breaking strain are searched.
    double* chunk_max_q = nullptr;
};

// The pair passes' fixed chunks (the AVX-512 bond pass's blocks of work): chunk c holds pairs [c kQChunk, (c + 1) kQChunk).
inline constexpr std::size_t kQChunk = 256;

// Psi: psi(q, i, j) -> the law's psi for the pair (the caller picks the law and the lambda rule).
// l0_u > 0: every element has radius l0_u / 2 (and 1 / l0^2 = inv_l0sq_u, no division).
// damping: per-pair coefficients (bonds); nullptr: c from the masses (contacts).
// Plastic (bonds under plastic relaxation only): the rest length is l0 = (r_i + r_j) rest_factor[e] (or l0_u
// rest_factor[e]) and q = r2 / l0^2; without it the loop is the default model's, instruction for instruction.
template <bool CompressionOnly, bool Plastic = false, class Damping, class Conduction, class Psi>
void pair_pass(std::size_t npairs, const std::uint32_t* I, const std::uint32_t* J, const double* damping,
               const Damping& dmp, const Conduction& cond, double l0_u, double inv_l0sq_u, const Psi& psi,
               const PairPassState& state, PairPassOut out, const double* rest_factor = nullptr) {
    static_assert(!(Plastic && CompressionOnly), "plastic rest lengths are a bond property");
    // Local copies: the stores into out.g cannot alias them, so they stay in registers across the loop.
    const PairPassState s = state;
    const bool uniform = l0_u > 0.0;
    const long nchunks = static_cast<long>((npairs + kQChunk - 1) / kQChunk);
    // nowait: the bond and contact passes are independent; the caller's barrier precedes the gather.
#pragma omp for schedule(static) nowait
    for (long ch = 0; ch < nchunks; ++ch) {
        const std::size_t e_lo = kQChunk * static_cast<std::size_t>(ch), e_hi = std::min(npairs, e_lo + kQChunk);
        double qmax = 0.0;
        for (std::size_t e = e_lo; e < e_hi; ++e) {
            const std::uint32_t i = I[e], j = J[e];
            const double dx = s.x[j] - s.x[i];
            const double dy = min_image_y(s.y[j] - s.y[i], s.L, s.halfL);
            const double r2 = dx * dx + dy * dy;
            double l0 = uniform ? l0_u : s.radius[i] + s.radius[j];
            if constexpr (Plastic) l0 *= rest_factor[e];
            const double l0sq = l0 * l0;
            const double q = (uniform && !Plastic) ? r2 * inv_l0sq_u : r2 / l0sq;
            if constexpr (!CompressionOnly) qmax = std::max(qmax, q);
            double c = 0.0, dvx = 0.0, dvy = 0.0;
            if constexpr (Damping::enabled) {
                c = CompressionOnly ? dmp.of_masses(s.mass[i], s.mass[j]) : damping[e];
                dvx = s.vx[j] - s.vx[i];
                dvy = s.vy[j] - s.vy[i];
            }
            double Ti = 0.0, Tj = 0.0;
            if constexpr (Conduction::enabled) {
                Ti = s.temperature[i];
                Tj = s.temperature[j];
            }
            const PairContribution r =
                evaluate_pair<CompressionOnly>(dmp, cond, s.h, psi(q, i, j), dx, dy, r2, l0sq, dvx, dvy, c, Ti, Tj);
            out.g[2 * e] = r.f_over_r * dx;
            out.g[2 * e + 1] = r.f_over_r * dy;
            if constexpr (Damping::enabled) out.power[e] = r.power;
            if constexpr (Conduction::enabled) out.heat[e] = r.heat;
        }
        if (out.chunk_max_q) out.chunk_max_q[ch] = qmax;
    }
}

struct PairSet {  // one pair list as the gather sees it
    const PairIndex* index;
    PairPassOut r;
    std::size_t size;  // number of pairs
};

struct GatherOut {
    double *fx, *fy, *power, *heat;  // per element: force, damping power (half of each pair's), heat inflow
};

// One pair list's arrays as plain pointers, so the gather's inner loops load nothing but the data.
struct GatherSet {
    const std::uint32_t *start, *end_start, *ends;
    const double *g, *power, *heat;
    explicit GatherSet(const PairSet& ps)
        : start(ps.index->start.data()), end_start(ps.index->end_start.data()), ends(ps.index->ends.data()), g(ps.r.g),
          power(ps.r.power), heat(ps.r.heat) {}
};

// (fx, fy) as one SSE2 register: a pair's force is one 16-byte load and one packed add or subtract, lane by lane the
// same IEEE operations as two scalar ones (so the same bits). GCC / Clang vector extension.
typedef double Vec2 __attribute__((vector_size(16)));
inline Vec2 load2(const double* p) {
    Vec2 v;
    __builtin_memcpy(&v, p, sizeof v);
    return v;
}

// Sums one element's pairs of one set: those it is first of (force -g, heat in), then those it is second of (+g, heat
// out), each in increasing pair index; half of each pair's damping power.
template <class Damping, class Conduction>
[[gnu::always_inline]] inline void gather_set(std::size_t p, const GatherSet& s, Vec2& f, double& pw, double& hq) {
    const std::uint32_t own_lo = s.start[p], own_hi = s.start[p + 1];
    for (std::uint32_t e = own_lo; e < own_hi; ++e) {
        f -= load2(s.g + 2 * e);
        if constexpr (Damping::enabled) pw += 0.5 * s.power[e];
        if constexpr (Conduction::enabled) hq += s.heat[e];
    }
    // The pairs p is second of lead its ends (their first elements are lower); its own pairs follow.
    for (std::uint32_t k = s.end_start[p], end = s.end_start[p + 1] - (own_hi - own_lo); k < end; ++k) {
        const std::uint32_t e = PairIndex::pair_of(s.ends[k]);
        f += load2(s.g + 2 * e);
        if constexpr (Damping::enabled) pw += 0.5 * s.power[e];
        if constexpr (Conduction::enabled) hq -= s.heat[e];
    }
}

// Writes every element's force (and power / heat when enabled): bonds, then contacts (Contacts: the contact list is
// not empty).
template <class Damping, class Conduction, bool Contacts>
void gather_loop(std::size_t n, const GatherSet& b, const GatherSet& c, GatherOut out) {
    const long nn = static_cast<long>(n);
#pragma omp for schedule(static)
    for (long pl = 0; pl < nn; ++pl) {
        const std::size_t p = static_cast<std::size_t>(pl);
        Vec2 f = {0.0, 0.0};
        double pw = 0.0, hq = 0.0;
        gather_set<Damping, Conduction>(p, b, f, pw, hq);
        if constexpr (Contacts) gather_set<Damping, Conduction>(p, c, f, pw, hq);
        out.fx[p] = f[0];
        out.fy[p] = f[1];
        if constexpr (Damping::enabled) out.power[p] = pw;
        if constexpr (Conduction::enabled) out.heat[p] = hq;
    }
}

template <class Damping, class Conduction>
void gather(std::size_t n, const PairSet& bonds, const PairSet& contacts, GatherOut out) {
    // Without contacts (a lattice before impact) the second set is skipped: the sums are the same.
    const GatherSet b(bonds), c(contacts);
    if (contacts.size > 0) gather_loop<Damping, Conduction, true>(n, b, c, out);
    else gather_loop<Damping, Conduction, false>(n, b, c, out);
}

} // namespace shockdem::dem::detail
