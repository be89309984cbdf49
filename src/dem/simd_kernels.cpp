// AVX-512 bond pass (simd_kernels.hpp): the scalar pair_pass<false, Damped, Heat> with the ForceTable lookup,
// eight bonds at a time. Compiled with -ffp-contract=off (src/CMakeLists.txt): every product and sum rounds on its
// own, as in the scalar code. Each line below names the scalar expression it reproduces.
#include "dem/simd_kernels.hpp"

#include <algorithm>
#include <atomic>

#include <omp.h>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// GCC 12's AVX-512 headers start some intrinsics from _mm512_undefined_pd(), which -W(maybe-)uninitialized reports.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#define SHOCKDEM_AVX512_KERNEL 1
#endif

namespace shockdem::dem::detail {

namespace {
std::atomic<bool> simd_enabled{true};

bool cpu_has_avx512() {
#ifdef SHOCKDEM_AVX512_KERNEL
    static const bool has = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
    return has;
#else
    return false;
#endif
}
} // namespace

bool simd_bond_pass_available() { return cpu_has_avx512() && simd_enabled.load(std::memory_order_relaxed); }
void set_simd_enabled(bool on) { simd_enabled.store(on, std::memory_order_relaxed); }
const char* simd_kernel_name() { return simd_bond_pass_available() ? "avx512" : "scalar"; }

#ifdef SHOCKDEM_AVX512_KERNEL
namespace {

#define SHOCKDEM_TARGET_AVX512 __attribute__((target("avx512f,avx512dq")))

// The first and second elements of the eight pairs from e0 (`left` of them remain): in place, or, fewer than eight
// left, copied into the tails with element 0 in the lanes past the end (valid, so every gather stays in bounds;
// those lanes' results are not stored).
inline void pair_lanes(const std::uint32_t* I, const std::uint32_t* J, std::size_t e0, std::size_t left,
                       std::uint32_t (&tail_i)[8], std::uint32_t (&tail_j)[8], const std::uint32_t*& pi,
                       const std::uint32_t*& pj) {
    pi = I + e0;
    pj = J + e0;
    if (left >= 8) return;
    for (std::size_t k = 0; k < left; ++k) tail_i[k] = pi[k], tail_j[k] = pj[k];
    pi = tail_i;
    pj = tail_j;
}

// v[k] = base[idx[k]], k = 0..7, from scalar loads. Not vgatherdpd: on AMD Zen 4 that instruction is microcoded
// and measured slower here than the scalar pass (8 gathers per 8 bonds: 29 vs 23 ns per particle-step).
SHOCKDEM_TARGET_AVX512 inline __m512d gather8(const double* base, const std::uint32_t* idx) {
    const __m128d a = _mm_loadh_pd(_mm_load_sd(base + idx[0]), base + idx[1]);
    const __m128d b = _mm_loadh_pd(_mm_load_sd(base + idx[2]), base + idx[3]);
    const __m128d c = _mm_loadh_pd(_mm_load_sd(base + idx[4]), base + idx[5]);
    const __m128d d = _mm_loadh_pd(_mm_load_sd(base + idx[6]), base + idx[7]);
    const __m256d lo = _mm256_insertf128_pd(_mm256_castpd128_pd256(a), b, 1);
    const __m256d hi = _mm256_insertf128_pd(_mm256_castpd128_pd256(c), d, 1);
    return _mm512_insertf64x4(_mm512_castpd256_pd512(lo), hi, 1);
}

// [row r | row s] of 4 coefficients each
SHOCKDEM_TARGET_AVX512 inline __m512d two_rows(const double* cr, const double* cs, std::int64_t r, std::int64_t s) {
    return _mm512_insertf64x4(_mm512_castpd256_pd512(_mm256_loadu_pd(cr + 4 * r)), _mm256_loadu_pd(cs + 4 * s), 1);
}

// The coefficient rows base[k] + 4 row[k] (4 doubles each) of 8 lanes, transposed: c0[k] = base[k][4 row[k]], ...
// c3[k]. Eight 32-byte loads and eight shuffles instead of four gathers.
SHOCKDEM_TARGET_AVX512 inline void rows8_at(const double* const* base, const std::int64_t* row, __m512d& c0, __m512d& c1,
                                            __m512d& c2, __m512d& c3) {
    const __m512d ab = two_rows(base[0], base[1], row[0], row[1]), cd = two_rows(base[2], base[3], row[2], row[3]);
    const __m512d ef = two_rows(base[4], base[5], row[4], row[5]), gh = two_rows(base[6], base[7], row[6], row[7]);
    // per 128-bit lane: lo = (a0 c0)(a2 c2)(b0 d0)(b2 d2), hi = (a1 c1)(a3 c3)(b1 d1)(b3 d3); the same for e..h
    const __m512d lo1 = _mm512_unpacklo_pd(ab, cd), hi1 = _mm512_unpackhi_pd(ab, cd);
    const __m512d lo2 = _mm512_unpacklo_pd(ef, gh), hi2 = _mm512_unpackhi_pd(ef, gh);
    const __m512i even = _mm512_setr_epi64(0, 4, 1, 5, 8, 12, 9, 13), odd = _mm512_setr_epi64(2, 6, 3, 7, 10, 14, 11, 15);
    c0 = _mm512_permutex2var_pd(lo1, even, lo2);
    c2 = _mm512_permutex2var_pd(lo1, odd, lo2);
    c1 = _mm512_permutex2var_pd(hi1, even, hi2);
    c3 = _mm512_permutex2var_pd(hi1, odd, hi2);
}

// rows8_at where lane k reads table c, or c_alt where bit k of `alt` is set (tables of one grid).
SHOCKDEM_TARGET_AVX512 inline void rows8(const double* c, const double* c_alt, unsigned alt, const std::int64_t* row,
                                         __m512d& c0, __m512d& c1, __m512d& c2, __m512d& c3) {
    const double* base[8];
    for (int k = 0; k < 8; ++k) base[k] = (alt >> k) & 1u ? c_alt : c;
    rows8_at(base, row, c0, c1, c2, c3);
}

// A table's cubic c0 + b (c1 + b (c2 + b c3)) for 8 lanes, in the scalar Horner order.
SHOCKDEM_TARGET_AVX512 inline __m512d horner8(__m512d c0, __m512d c1, __m512d c2, __m512d c3, __m512d b) {
    return _mm512_add_pd(c0, _mm512_mul_pd(b, _mm512_add_pd(c1, _mm512_mul_pd(b, _mm512_add_pd(c2, _mm512_mul_pd(b, c3))))));
}

// ForceTable::psi's coordinate for 8 lanes: t = (q - q_min) * inv_dq; tc = std::min(n, std::max(-1.0, t)) (MAXPD /
// MINPD return their second operand unless the first is strictly greater / smaller: std::max(-1, t), std::min(n, tc));
// k = tc < 0 ? -1 : (long)tc, as a double, truncated in place (+ 0 makes a truncated -0 the +0 of (double)(long));
// b = t - k; the coefficient row k + 1. (Not a round trip through int32: that narrowing conversion and its way back
// were a third of the bond pass's first stage on Zen 4.)
SHOCKDEM_TARGET_AVX512 inline void force_table_coordinate8(__m512d q, __m512d q_min, __m512d inv_dq, __m512d n,
                                                           __m512d& b, __m512i& row) {
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), minus1 = _mm512_set1_pd(-1.0);
    const __m512d t = _mm512_mul_pd(_mm512_sub_pd(q, q_min), inv_dq);
    const __m512d tc = _mm512_min_pd(_mm512_max_pd(t, minus1), n);
    __m512d k = _mm512_add_pd(_mm512_roundscale_pd(tc, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC), zero);
    k = _mm512_mask_mov_pd(k, _mm512_cmp_pd_mask(tc, zero, _CMP_LT_OQ), minus1);
    b = _mm512_sub_pd(t, k);
    row = _mm512_cvttpd_epi64(_mm512_add_pd(k, one));
}

// bracket_lambda(lam, n) for 8 lanes: t = lam n; k = t > 0 ? (size_t)t : 0, k >= n -> n - 1 (as a double); w = t - k.
SHOCKDEM_TARGET_AVX512 inline void bracket_lambda8(__m512d lam, double n, __m512d& k, __m512d& w) {
    const __m512d nv = _mm512_set1_pd(n);
    const __m512d t = _mm512_mul_pd(lam, nv);
    k = _mm512_maskz_roundscale_pd(_mm512_cmp_pd_mask(t, _mm512_setzero_pd(), _CMP_GT_OQ), t,
                                   _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    k = _mm512_mask_mov_pd(k, _mm512_cmp_pd_mask(k, nv, _CMP_GE_OQ), _mm512_set1_pd(n - 1.0));
    w = _mm512_sub_pd(t, k);
}

// ForceTable::psi(q) of lambda node node[k] for the lanes of m (UniaxialTabulatedBond::force_node(k).psi): nodes 0 and
// st.intervals on the pure phases' grid g, the interior ones on st.interior. Lanes outside m read row 0 of node 0.
SHOCKDEM_TARGET_AVX512 inline __m512d node_psi8(const LambdaStackView& st, const ForceTable::View& g, __m512d q,
                                                __m512i node, __mmask8 m) {
    const __mmask8 interior = _mm512_cmpgt_epi64_mask(node, _mm512_setzero_si512()) &
                              _mm512_cmplt_epi64_mask(node, _mm512_set1_epi64(static_cast<long long>(st.intervals)));
    const ForceTable::View& gi = st.interior;
    const __m512d q_min = _mm512_mask_mov_pd(_mm512_set1_pd(g.q_min), interior, _mm512_set1_pd(gi.q_min));
    const __m512d inv_dq = _mm512_mask_mov_pd(_mm512_set1_pd(g.inv_dq), interior, _mm512_set1_pd(gi.inv_dq));
    const __m512d n = _mm512_mask_mov_pd(_mm512_set1_pd(g.n), interior, _mm512_set1_pd(gi.n));
    __m512d b;
    __m512i r;
    force_table_coordinate8(q, q_min, inv_dq, n, b, r);  // on this node's grid
    alignas(64) std::int64_t row[8], nd[8];
    _mm512_store_si512(row, _mm512_maskz_mov_epi64(m, r));
    _mm512_store_si512(nd, _mm512_maskz_mov_epi64(m, node));
    const double* base[8];
    for (int l = 0; l < 8; ++l) base[l] = st.node[nd[l]];
    __m512d c0, c1, c2, c3;
    rows8_at(base, row, c0, c1, c2, c3);
    return horner8(c0, c1, c2, c3, b);
}

// UniaxialTabulatedBond::mixed_psi(q, lam) for the lanes of m (0 < lam < 1): interpolate_lambda over the stack.
SHOCKDEM_TARGET_AVX512 inline __m512d mixed_psi8(const LambdaStackView& st, const ForceTable::View& g, __m512d q,
                                                 __m512d lam, __mmask8 m) {
    const __m512d zero = _mm512_setzero_pd();
    __m512d k, w;
    bracket_lambda8(lam, static_cast<double>(st.intervals), k, w);
    const __m512i node = _mm512_cvttpd_epi64(k);
    const __m512d lo = node_psi8(st, g, q, node, m);
    // w == 0 ? lo : lerp_lambda(lo, hi, w) = lo + w * (hi - lo)   (a NaN w lerps, as there)
    const __mmask8 m2 = m & _mm512_cmp_pd_mask(w, zero, _CMP_NEQ_UQ);
    if (!m2) return lo;
    const __m512d hi = node_psi8(st, g, q, _mm512_add_epi64(node, _mm512_set1_epi64(1)), m2);
    return _mm512_mask_mov_pd(lo, m2, _mm512_add_pd(lo, _mm512_mul_pd(w, _mm512_sub_pd(hi, lo))));
}

// Four vectors of 8 lanes (lane k = bond k) stored as 8 rows of 4, row k = (p0[k], p1[k], p2[k], p3[k]), at out (the
// first `lanes` rows): the transpose of rows8.
SHOCKDEM_TARGET_AVX512 inline void store_quads(double* out, std::size_t lanes, __m512d p0, __m512d p1, __m512d p2,
                                               __m512d p3) {
    // per 128-bit lane m: t0 = (p0, p1)[2m], t1 = (p0, p1)[2m + 1], t2 = (p2, p3)[2m], t3 = (p2, p3)[2m + 1]
    const __m512d t0 = _mm512_unpacklo_pd(p0, p1), t1 = _mm512_unpackhi_pd(p0, p1);
    const __m512d t2 = _mm512_unpacklo_pd(p2, p3), t3 = _mm512_unpackhi_pd(p2, p3);
    const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), hi = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    const __m512d r02 = _mm512_permutex2var_pd(t0, lo, t2), r13 = _mm512_permutex2var_pd(t1, lo, t3);  // rows 0 2, 1 3
    const __m512d r46 = _mm512_permutex2var_pd(t0, hi, t2), r57 = _mm512_permutex2var_pd(t1, hi, t3);  // rows 4 6, 5 7
    const __m512i first = _mm512_setr_epi64(0, 1, 2, 3, 8, 9, 10, 11), second = _mm512_setr_epi64(4, 5, 6, 7, 12, 13, 14, 15);
    const __m512d rows[4] = {_mm512_permutex2var_pd(r02, first, r13), _mm512_permutex2var_pd(r02, second, r13),
                             _mm512_permutex2var_pd(r46, first, r57), _mm512_permutex2var_pd(r46, second, r57)};
    for (std::size_t v = 0; v < 4; ++v) {  // rows 2v, 2v + 1
        if (2 * v >= lanes) break;
        const __mmask8 mk = 2 * v + 1 < lanes ? __mmask8(0xFF) : __mmask8(0x0F);
        _mm512_mask_storeu_pd(out + 8 * v, mk, rows[v]);
    }
}

template <bool Damped, bool Heat, bool Uniform, bool Mixed>
SHOCKDEM_TARGET_AVX512 void bond_pass_avx512_impl(const BondPassArgs& a) {
    const PairPassState s = a.state;
    const ForceTable::View tv = a.table;
    const std::size_t np = a.npairs;
    const __m512d L = _mm512_set1_pd(s.L), halfL = _mm512_set1_pd(s.halfL), neg_halfL = _mm512_set1_pd(-s.halfL);
    const __m512d inv_l0sq = _mm512_set1_pd(a.inv_l0sq_u), q_min = _mm512_set1_pd(tv.q_min);
    const __m512d inv_dq = _mm512_set1_pd(tv.inv_dq), n_max = _mm512_set1_pd(tv.n);
    const __m512d one = _mm512_set1_pd(1.0), zero = _mm512_setzero_pd();
    const __m512d h = _mm512_set1_pd(s.h), G = _mm512_set1_pd(a.conductance), half = _mm512_set1_pd(0.5);
    // (gx, gy) of 8 pairs -> two rows of interleaved (gx_e, gy_e): lane k < 8 of gx, k >= 8 of gy
    const __m512i lo_pairs = _mm512_setr_epi64(0, 8, 1, 9, 2, 10, 3, 11);
    const __m512i hi_pairs = _mm512_setr_epi64(4, 12, 5, 13, 6, 14, 7, 15);
    // Two stages per chunk of kChunk bonds, through buffers in L1: the geometry (loads of both elements, the
    // table coordinate) of every block first, then the table lookups and forces. One stage per block would be a
    // chain of ~140 cycles of latency whose waiting vector instructions fill the scheduler: measured no faster than
    // the scalar pass. Split, each stage's blocks are independent of each other and overlap.
    constexpr std::size_t kChunk = kQChunk;  // the chunks of PairPassOut::chunk_max_q
    const long nchunks = static_cast<long>((np + kChunk - 1) / kChunk);
#pragma omp for schedule(static) nowait
    for (long ch = 0; ch < nchunks; ++ch) {
        __m512d qmax = zero;  // the chunk's largest q (PairPassOut::chunk_max_q); lanes past the end are masked out
        const std::size_t c_begin = kChunk * static_cast<std::size_t>(ch);
        const std::size_t c_end = std::min(np, c_begin + kChunk);
        const std::size_t nblk = (c_end - c_begin + 7) / 8;
        alignas(64) double buf_dx[kChunk], buf_dy[kChunk], buf_b[kChunk], buf_damp[Damped ? kChunk : 1];
        alignas(64) std::int64_t buf_row[kChunk];
        // Mixed: per block the lanes on the product's table and the lanes between the phases, with their q, lam
        alignas(64) double buf_q[Mixed ? kChunk : 1], buf_lam[Mixed ? kChunk : 1];
        unsigned char buf_product[Mixed ? kChunk / 8 : 1], buf_between[Mixed ? kChunk / 8 : 1];
        for (std::size_t q8 = 0; q8 < nblk; ++q8) {  // stage 1: geometry
            const std::size_t e0 = c_begin + 8 * q8, left = c_end - e0;
            const std::uint32_t *pi, *pj;
            std::uint32_t tail_i[8] = {}, tail_j[8] = {};
            pair_lanes(a.I, a.J, e0, left, tail_i, tail_j, pi, pj);
            // dx = x[j] - x[i]; dy = y[j] - y[i]
            const __m512d dx = _mm512_sub_pd(gather8(s.x, pj), gather8(s.x, pi));
            __m512d dy = _mm512_sub_pd(gather8(s.y, pj), gather8(s.y, pi));
            // dy -= dy > halfL ? L : 0.0; dy += dy < -halfL ? L : 0.0   (the zero is subtracted / added too)
            dy = _mm512_sub_pd(dy, _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, halfL, _CMP_GT_OQ), L));
            dy = _mm512_add_pd(dy, _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, neg_halfL, _CMP_LT_OQ), L));
            // r2 = dx * dx + dy * dy
            const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
            __m512d q;
            if constexpr (Uniform) {
                q = _mm512_mul_pd(r2, inv_l0sq);  // q = r2 * inv_l0sq_u
            } else {
                // l0 = radius[i] + radius[j]; q = r2 / (l0 * l0)
                const __m512d l0 = _mm512_add_pd(gather8(s.radius, pi), gather8(s.radius, pj));
                q = _mm512_div_pd(r2, _mm512_mul_pd(l0, l0));
            }
            qmax = _mm512_mask_max_pd(qmax, left >= 8 ? __mmask8(0xFF) : __mmask8((1u << left) - 1u), q, qmax);
            if constexpr (Mixed) {
                // lam = 0.5 * (lam[i] + lam[j]); psi(q, lam): lam == 0 parent, !(lam < 1) product, else between
                const __m512d lam = _mm512_mul_pd(half, _mm512_add_pd(gather8(s.lambda, pi), gather8(s.lambda, pj)));
                const __mmask8 parent = _mm512_cmp_pd_mask(lam, zero, _CMP_EQ_OQ);
                const __mmask8 between = __mmask8(~parent & _mm512_cmp_pd_mask(lam, one, _CMP_LT_OQ));
                buf_product[q8] = static_cast<unsigned char>(~parent & ~between);
                buf_between[q8] = static_cast<unsigned char>(between);
                if (between) {
                    _mm512_store_pd(buf_q + 8 * q8, q);
                    _mm512_store_pd(buf_lam + 8 * q8, lam);
                }
            }
            // ForceTable::psi's coordinate b and row
            __m512d b;
            __m512i row;
            force_table_coordinate8(q, q_min, inv_dq, n_max, b, row);
            _mm512_store_pd(buf_b + 8 * q8, b);
            _mm512_store_si512(buf_row + 8 * q8, row);
            _mm512_store_pd(buf_dx + 8 * q8, dx);
            _mm512_store_pd(buf_dy + 8 * q8, dy);
            const __mmask8 m = left >= 8 ? __mmask8(0xFF) : __mmask8((1u << left) - 1u);
            if constexpr (Damped) {
                const __m512d c = _mm512_maskz_loadu_pd(m, a.damping + e0);
                // inv_l = 1 / sqrt(r2); vn = ((vx[j] - vx[i]) dx + (vy[j] - vy[i]) dy) inv_l
                const __m512d inv_l = _mm512_div_pd(one, _mm512_sqrt_pd(r2));
                const __m512d dvx = _mm512_sub_pd(gather8(s.vx, pj), gather8(s.vx, pi));
                const __m512d dvy = _mm512_sub_pd(gather8(s.vy, pj), gather8(s.vy, pi));
                const __m512d vn = _mm512_mul_pd(_mm512_add_pd(_mm512_mul_pd(dvx, dx), _mm512_mul_pd(dvy, dy)), inv_l);
                // the damping term c * vn * inv_l of f_over_r; power = c * vn * vn
                const __m512d cvn = _mm512_mul_pd(c, vn);
                _mm512_store_pd(buf_damp + 8 * q8, _mm512_mul_pd(cvn, inv_l));
                _mm512_mask_storeu_pd(a.out.power + e0, m, _mm512_mul_pd(cvn, vn));
            }
            if constexpr (Heat) {
                // heat = conductance * (T[j] - T[i])
                const __m512d dT = _mm512_sub_pd(gather8(s.temperature, pj), gather8(s.temperature, pi));
                _mm512_mask_storeu_pd(a.out.heat + e0, m, _mm512_mul_pd(G, dT));
            }
        }
        for (std::size_t q8 = 0; q8 < nblk; ++q8) {  // stage 2: table and forces
            const std::size_t e0 = c_begin + 8 * q8, left = c_end - e0;
            __m512d c0, c1, c2, c3;
            rows8(tv.c, a.product.c, Mixed ? buf_product[q8] : 0u, buf_row + 8 * q8, c0, c1, c2, c3);
            // the cubic; f_over_r = h * psi
            __m512d psi = horner8(c0, c1, c2, c3, _mm512_load_pd(buf_b + 8 * q8));
            if constexpr (Mixed) {
                if (const unsigned between = buf_between[q8]; between && a.stack.intervals > 0) {
                    psi = _mm512_mask_mov_pd(psi, static_cast<__mmask8>(between),
                                             mixed_psi8(a.stack, tv, _mm512_load_pd(buf_q + 8 * q8),
                                                        _mm512_load_pd(buf_lam + 8 * q8), static_cast<__mmask8>(between)));
                } else if (between) {  // the law's own interpolation, lane by lane
                    alignas(64) double v[8];
                    _mm512_store_pd(v, psi);
                    for (unsigned k = 0; k < 8; ++k)
                        if ((between >> k) & 1u) v[k] = a.mixed_psi(a.law, buf_q[8 * q8 + k], buf_lam[8 * q8 + k]);
                    psi = _mm512_load_pd(v);
                }
            }
            __m512d f = _mm512_mul_pd(h, psi);
            if constexpr (Damped) f = _mm512_sub_pd(f, _mm512_load_pd(buf_damp + 8 * q8));  // f_over_r -= c vn inv_l
            // g = f_over_r * (dx, dy), interleaved per pair
            const __m512d gx = _mm512_mul_pd(f, _mm512_load_pd(buf_dx + 8 * q8));
            const __m512d gy = _mm512_mul_pd(f, _mm512_load_pd(buf_dy + 8 * q8));
            double* g = a.out.g + 2 * e0;
            if (left >= 8) {
                _mm512_storeu_pd(g, _mm512_permutex2var_pd(gx, lo_pairs, gy));
                _mm512_storeu_pd(g + 8, _mm512_permutex2var_pd(gx, hi_pairs, gy));
            } else {
                const unsigned lanes = 2u * static_cast<unsigned>(left);  // doubles to store, 2..14
                const __mmask8 m0 = lanes >= 8 ? __mmask8(0xFF) : __mmask8((1u << lanes) - 1u);
                const __mmask8 m1 = lanes > 8 ? __mmask8((1u << (lanes - 8)) - 1u) : __mmask8(0);
                _mm512_mask_storeu_pd(g, m0, _mm512_permutex2var_pd(gx, lo_pairs, gy));
                _mm512_mask_storeu_pd(g + 8, m1, _mm512_permutex2var_pd(gx, hi_pairs, gy));
            }
        }
        if (a.out.chunk_max_q) a.out.chunk_max_q[ch] = _mm512_reduce_max_pd(qmax);
    }
}

} // namespace

namespace {
// strain_products (strain.hpp) of bonds [lo, hi), eight at a time: the geometry of the bond pass's stage 1.
SHOCKDEM_TARGET_AVX512 void strain_pass_avx512_impl(const StrainPassArgs& a, std::size_t lo, std::size_t hi) {
    const __m512d L = _mm512_set1_pd(a.L), halfL = _mm512_set1_pd(a.halfL), neg_halfL = _mm512_set1_pd(-a.halfL);
    const __m512d one = _mm512_set1_pd(1.0);
    for (std::size_t e0 = lo; e0 < hi; e0 += 8) {
        const std::size_t left = hi - e0;
        const std::uint32_t *pi, *pj;
        std::uint32_t tail_i[8] = {}, tail_j[8] = {};
        pair_lanes(a.I, a.J, e0, left, tail_i, tail_j, pi, pj);
        const __mmask8 m = left >= 8 ? __mmask8(0xFF) : __mmask8((1u << left) - 1u);
        // dx = x[j] - x[i]; dy = min_image_y(y[j] - y[i]); r2 = dx dx + dy dy
        const __m512d dx = _mm512_sub_pd(gather8(a.x, pj), gather8(a.x, pi));
        __m512d dy = _mm512_sub_pd(gather8(a.y, pj), gather8(a.y, pi));
        dy = _mm512_sub_pd(dy, _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, halfL, _CMP_GT_OQ), L));
        dy = _mm512_add_pd(dy, _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(dy, neg_halfL, _CMP_LT_OQ), L));
        const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
        const __m512d rx = _mm512_maskz_loadu_pd(m, a.ref_dx + e0), ry = _mm512_maskz_loadu_pd(m, a.ref_dy + e0);
        // s2 = r2 * (1 / (dX dX + dY dY)); lanes past the end divide 1 by 0 (masked out)
        const __m512d inv = _mm512_div_pd(one, _mm512_add_pd(_mm512_mul_pd(rx, rx), _mm512_mul_pd(ry, ry)));
        _mm512_mask_storeu_pd(a.s2 + e0, m, _mm512_mul_pd(r2, inv));
        store_quads(a.quad + 4 * e0, std::min<std::size_t>(left, 8), _mm512_mul_pd(dx, rx), _mm512_mul_pd(dx, ry),
                    _mm512_mul_pd(dy, rx), _mm512_mul_pd(dy, ry));
    }
}
} // namespace

void strain_pass_avx512(const StrainPassArgs& a, std::size_t lo, std::size_t hi) { strain_pass_avx512_impl(a, lo, hi); }

namespace {
template <bool Fused>
SHOCKDEM_TARGET_AVX512 double kick_drift_avx512_impl(const KickDriftArgs& k, std::size_t lo, std::size_t hi) {
    const __m512d hdt = _mm512_set1_pd(k.hdt), dt = _mm512_set1_pd(k.dt), L = _mm512_set1_pd(k.L);
    const __m512d ylo = _mm512_set1_pd(k.ylo), yhi = _mm512_set1_pd(k.yhi);
    __m512d vmax2 = _mm512_setzero_pd();
    for (std::size_t i = lo; i < hi; i += 8) {
        const __mmask8 m = hi - i >= 8 ? __mmask8(0xFF) : __mmask8((1u << (hi - i)) - 1u);
        // ax = fx * im; ux = vx (+ hdt ax) + hdt ax
        const __m512d im = _mm512_maskz_loadu_pd(m, k.inv_mass + i);
        const __m512d ax = _mm512_mul_pd(_mm512_maskz_loadu_pd(m, k.fx + i), im);
        const __m512d ay = _mm512_mul_pd(_mm512_maskz_loadu_pd(m, k.fy + i), im);
        __m512d ux = _mm512_maskz_loadu_pd(m, k.vx + i), uy = _mm512_maskz_loadu_pd(m, k.vy + i);
        if constexpr (Fused) {
            ux = _mm512_add_pd(ux, _mm512_mul_pd(hdt, ax));
            uy = _mm512_add_pd(uy, _mm512_mul_pd(hdt, ay));
        }
        ux = _mm512_add_pd(ux, _mm512_mul_pd(hdt, ax));
        uy = _mm512_add_pd(uy, _mm512_mul_pd(hdt, ay));
        _mm512_mask_storeu_pd(k.vx + i, m, ux);
        _mm512_mask_storeu_pd(k.vy + i, m, uy);
        // vmax2 = std::max(vmax2, ux ux + uy uy): MAXPD keeps its second operand unless the first is greater
        vmax2 = _mm512_max_pd(_mm512_add_pd(_mm512_mul_pd(ux, ux), _mm512_mul_pd(uy, uy)), vmax2);
        // x += dt ux; yy = y + dt uy; yy -= yy >= yhi ? L : 0; yy += yy < ylo ? L : 0
        _mm512_mask_storeu_pd(k.x + i, m, _mm512_add_pd(_mm512_maskz_loadu_pd(m, k.x + i), _mm512_mul_pd(dt, ux)));
        __m512d yy = _mm512_add_pd(_mm512_maskz_loadu_pd(m, k.y + i), _mm512_mul_pd(dt, uy));
        yy = _mm512_sub_pd(yy, _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(yy, yhi, _CMP_GE_OQ), L));
        yy = _mm512_add_pd(yy, _mm512_maskz_mov_pd(_mm512_cmp_pd_mask(yy, ylo, _CMP_LT_OQ), L));
        _mm512_mask_storeu_pd(k.y + i, m, yy);
    }
    // lanes past the end hold 0 (masked loads); max is exact, so the order of the lanes does not matter
    return _mm512_reduce_max_pd(vmax2);
}
} // namespace

template <bool Fused>
double kick_drift_avx512(const KickDriftArgs& k, std::size_t lo, std::size_t hi) {
    return kick_drift_avx512_impl<Fused>(k, lo, hi);
}

namespace {
// One cubic of PairEnergyTable::node for 8 lanes: the 4 coefficients at table + 4 rows[k], c0 + b (c1 + b (c2 + b c3)).
SHOCKDEM_TARGET_AVX512 inline __m512d ledger_cubic(const double* table, const std::int64_t* rows, __m512d b) {
    __m512d c0, c1, c2, c3;
    rows8(table, table, 0u, rows, c0, c1, c2, c3);
    return horner8(c0, c1, c2, c3, b);
}

// PairEnergyTable::evaluate at (q = r2 / l^2, lam) for 8 lanes, then energy_force's e = h l^2 Phi, f = h psi (zero for
// a contact out of touch). off: lanes whose q is off the grid (the law itself answers there: the caller).
SHOCKDEM_TARGET_AVX512 inline void ledger_energy_force(const LedgerPairArgs& a, bool compression_only, __m512d r2,
                                                       __m512d l, __m512d lm, __m512d& e, __m512d& f, __mmask8& off) {
    const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0);
    const __m512d lsq = _mm512_mul_pd(l, l);
    // compression_only && r2 >= l0sq: e = f = 0 (no lookup)
    const __mmask8 out_of_touch = compression_only ? _mm512_cmp_pd_mask(r2, lsq, _CMP_GE_OQ) : __mmask8{0};
    // t = (q - q_min) * inv_dq; !(t >= 0 && t < n): the law
    const __m512d t = _mm512_mul_pd(_mm512_sub_pd(_mm512_div_pd(r2, lsq), _mm512_set1_pd(a.q_min)), _mm512_set1_pd(a.inv_dq));
    const __mmask8 inside = _mm512_cmp_pd_mask(t, zero, _CMP_GE_OQ) & _mm512_cmp_pd_mask(t, _mm512_set1_pd(a.n), _CMP_LT_OQ);
    off = static_cast<__mmask8>(~inside & ~out_of_touch);
    const __mmask8 use = static_cast<__mmask8>(inside & ~out_of_touch);
    // k = size_t(t); b = t - k (lanes not used: interval 0)
    const __m512d kq = _mm512_maskz_roundscale_pd(use, t, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC);
    const __m512d b = _mm512_sub_pd(t, kq);
    // the node(s): lam == 0 || nodes == 1: node 0; !(lam < 1): the last; else bracket_lambda(lam, nodes - 1)
    const double N = static_cast<double>(a.nodes - 1);
    const __mmask8 first = a.nodes == 1 ? __mmask8{0xff} : _mm512_cmp_pd_mask(lm, zero, _CMP_EQ_OQ);
    const __mmask8 last = static_cast<__mmask8>(~first & ~_mm512_cmp_pd_mask(lm, one, _CMP_LT_OQ));
    __m512d kl, w;
    bracket_lambda8(lm, N, kl, w);
    const __mmask8 single = first | last;
    kl = _mm512_mask_mov_pd(kl, first, zero);
    kl = _mm512_mask_mov_pd(kl, last, _mm512_set1_pd(N));
    w = _mm512_mask_mov_pd(w, single, zero);
    const __mmask8 two = static_cast<__mmask8>(use & _mm512_cmp_pd_mask(w, zero, _CMP_NEQ_UQ));
    // rows of 4 coefficients: energy 2 (m intervals + k), force that + 1; the upper node intervals rows further
    const __m512d rowd = _mm512_maskz_add_pd(use, _mm512_mul_pd(kl, _mm512_set1_pd(static_cast<double>(a.intervals))), kq);
    alignas(64) std::int64_t row_e[8], row_f[8], row_e1[8], row_f1[8];
    const __m512i row = _mm512_slli_epi64(_mm512_cvttpd_epi64(rowd), 1);
    const __m512i step = _mm512_set1_epi64(static_cast<long long>(2 * a.intervals));
    _mm512_store_si512(row_e, row);
    _mm512_store_si512(row_f, _mm512_add_epi64(row, _mm512_set1_epi64(1)));
    _mm512_store_si512(row_e1, _mm512_mask_add_epi64(row, two, row, step));
    _mm512_store_si512(row_f1, _mm512_add_epi64(_mm512_mask_add_epi64(row, two, row, step), _mm512_set1_epi64(1)));
    __m512d phi = ledger_cubic(a.table, row_e, b), psi = ledger_cubic(a.table, row_f, b);
    if (two) {
        // lerp_lambda: lo + w * (hi - lo)
        const __m512d phi1 = ledger_cubic(a.table, row_e1, b), psi1 = ledger_cubic(a.table, row_f1, b);
        phi = _mm512_mask_add_pd(phi, two, phi, _mm512_mul_pd(w, _mm512_sub_pd(phi1, phi)));
        psi = _mm512_mask_add_pd(psi, two, psi, _mm512_mul_pd(w, _mm512_sub_pd(psi1, psi)));
    }
    const __m512d h = _mm512_set1_pd(a.h);
    // f = h psi; e = h l^2 Phi
    f = _mm512_maskz_mul_pd(use, h, psi);
    e = _mm512_maskz_mul_pd(use, _mm512_mul_pd(h, lsq), phi);
}

SHOCKDEM_TARGET_AVX512 void ledger_pairs_impl(const LedgerPairArgs& a, bool compression_only, const std::uint32_t* sel,
                                              std::size_t count, double* out, std::uint8_t* fallback) {
    for (std::size_t e0 = 0; e0 < count; e0 += 8) {
        const std::size_t left = std::min<std::size_t>(8, count - e0);
        std::uint32_t ii[8], jj[8];
        for (std::size_t k = 0; k < 8; ++k) {
            const std::uint32_t b = sel[e0 + (k < left ? k : 0)];  // lanes past the end repeat the first pair
            ii[k] = a.pi[b];
            jj[k] = a.pj[b];
        }
        // dx = x[j] - x[i]; dy = box.min_image_dy(y[j] - y[i]) (if dy > L/2: dy - L; else if dy < -L/2: dy + L)
        const __m512d dx = _mm512_sub_pd(gather8(a.x, jj), gather8(a.x, ii));
        __m512d dy = _mm512_sub_pd(gather8(a.y, jj), gather8(a.y, ii));
        if (a.periodic) {
            const __m512d L = _mm512_set1_pd(a.Ly), hL = _mm512_set1_pd(0.5 * a.Ly), mhL = _mm512_set1_pd(-(0.5 * a.Ly));
            const __mmask8 gt = _mm512_cmp_pd_mask(dy, hL, _CMP_GT_OQ);
            const __mmask8 lt = static_cast<__mmask8>(~gt & _mm512_cmp_pd_mask(dy, mhL, _CMP_LT_OQ));
            dy = _mm512_mask_sub_pd(dy, gt, dy, L);
            dy = _mm512_mask_add_pd(dy, lt, dy, L);
        }
        const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
        // l1 = rad[i] + rad[j], l0 = rad_seen[i] + rad_seen[j]; lm = 0.5 (lam[i] + lam[j]) for both
        const __m512d half = _mm512_set1_pd(0.5);
        const __m512d l1 = _mm512_add_pd(gather8(a.rad, ii), gather8(a.rad, jj));
        const __m512d l0 = _mm512_add_pd(gather8(a.rad_seen, ii), gather8(a.rad_seen, jj));
        const __m512d lm1 = _mm512_mul_pd(half, _mm512_add_pd(gather8(a.lam, ii), gather8(a.lam, jj)));
        const __m512d lm0 = _mm512_mul_pd(half, _mm512_add_pd(gather8(a.lam_seen, ii), gather8(a.lam_seen, jj)));
        __m512d e1, f1, e0v, f0;
        __mmask8 off1, off0;
        ledger_energy_force(a, compression_only, r2, l1, lm1, e1, f1, off1);
        ledger_energy_force(a, compression_only, r2, l0, lm0, e0v, f0, off0);
        // dvd = dx (vx[j] - vx[i]) + dy (vy[j] - vy[i]); e1 - e0 + hdt (f1 - f0) dvd
        const __m512d dvd = _mm512_add_pd(_mm512_mul_pd(dx, _mm512_sub_pd(gather8(a.vx, jj), gather8(a.vx, ii))),
                                          _mm512_mul_pd(dy, _mm512_sub_pd(gather8(a.vy, jj), gather8(a.vy, ii))));
        const __m512d r = _mm512_add_pd(_mm512_sub_pd(e1, e0v),
                                        _mm512_mul_pd(_mm512_mul_pd(_mm512_set1_pd(a.hdt), _mm512_sub_pd(f1, f0)), dvd));
        alignas(64) double v[8];
        _mm512_store_pd(v, r);
        const unsigned offm = static_cast<unsigned>(off1 | off0);
        for (std::size_t k = 0; k < left; ++k) {
            out[e0 + k] = v[k];
            fallback[e0 + k] = static_cast<std::uint8_t>((offm >> k) & 1u);
        }
    }
}
} // namespace

void ledger_pairs_avx512(const LedgerPairArgs& a, bool compression_only, const std::uint32_t* sel, std::size_t count,
                         double* out, std::uint8_t* fallback) {
    ledger_pairs_impl(a, compression_only, sel, count, out, fallback);
}

template <class Damping, class Conduction>
void bond_pass_avx512(const BondPassArgs& a) {
    constexpr bool Damped = Damping::enabled, Heat = Conduction::enabled;
    const bool uniform = a.l0_u > 0.0, mixed = a.mixed_psi != nullptr;
    if (mixed) {
        if (uniform) bond_pass_avx512_impl<Damped, Heat, true, true>(a);
        else bond_pass_avx512_impl<Damped, Heat, false, true>(a);
    } else {
        if (uniform) bond_pass_avx512_impl<Damped, Heat, true, false>(a);
        else bond_pass_avx512_impl<Damped, Heat, false, false>(a);
    }
}

#else

// never called: simd_bond_pass_available() is false
template <class Damping, class Conduction>
void bond_pass_avx512(const BondPassArgs&) {}
void strain_pass_avx512(const StrainPassArgs&, std::size_t, std::size_t) {}
template <bool Fused>
double kick_drift_avx512(const KickDriftArgs&, std::size_t, std::size_t) { return 0.0; }
void ledger_pairs_avx512(const LedgerPairArgs&, bool, const std::uint32_t*, std::size_t, double*, std::uint8_t*) {}

#endif

template double kick_drift_avx512<false>(const KickDriftArgs&, std::size_t, std::size_t);
template double kick_drift_avx512<true>(const KickDriftArgs&, std::size_t, std::size_t);

template void bond_pass_avx512<NoDamping, NoConduction>(const BondPassArgs&);
template void bond_pass_avx512<NoDamping, FourierConduction>(const BondPassArgs&);
template void bond_pass_avx512<CentralDamping, NoConduction>(const BondPassArgs&);
template void bond_pass_avx512<CentralDamping, FourierConduction>(const BondPassArgs&);

} // namespace shockdem::dem::detail
