// Eight mixture Newtons side by side (mixture_batch.hpp). Each line names the scalar expression of
// mixture_pressure_newton / HermiteTable it reproduces; -ffp-contract=off (src/CMakeLists.txt) keeps every product
// and sum rounding on its own, as there.
#include "thermo/mixture_batch.hpp"

#include <algorithm>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>
#define SHOCKDEM_MIXTURE_AVX512 1
#endif

namespace shockdem::thermo {

bool mixture_batch_available(const MixturePhase& parent, const MixturePhase& product) {
#ifdef SHOCKDEM_MIXTURE_AVX512
    static const bool cpu = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
    return cpu && parent.murnaghan() && product.murnaghan();
#else
    (void)parent;
    (void)product;
    return false;
#endif
}

#ifdef SHOCKDEM_MIXTURE_AVX512
namespace {

struct Consts {
    double p_min, start_low, tol, B0a, B0b, KB0a, KB0b;
};

__attribute__((target("avx512f,avx512dq"))) void batch8(const Consts& k, const numerics::HermiteTable<2>::View& t,
                                                         unsigned count, const double* V_in, const double* lam_in,
                                                         const double* p_in, double* p_out, MixtureLane* status) {
    const __mmask8 lanes = static_cast<__mmask8>((1u << count) - 1u);
    const __m512d one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5), sign = _mm512_set1_pd(-0.0);
    const __m512d p_min = _mm512_set1_pd(k.p_min);
    const __m512d V = _mm512_maskz_loadu_pd(lanes, V_in);
    const __m512d w1 = _mm512_maskz_loadu_pd(lanes, lam_in);
    const __m512d w0 = _mm512_sub_pd(one, w1);  // 1.0 - lambda
    const __m512d p0 = _mm512_maskz_loadu_pd(lanes, p_in);
    // p = p_start > p_min ? p_start : 0.5 * p_min
    __m512d p = _mm512_mask_mov_pd(_mm512_set1_pd(k.start_low), _mm512_cmp_pd_mask(p0, p_min, _CMP_GT_OQ), p0);
    const __m512d x_min = _mm512_set1_pd(t.x_min), x_max = _mm512_set1_pd(t.x_max), inv_h = _mm512_set1_pd(t.inv_h);
    const __m512d n = _mm512_set1_pd(t.n), n_last = _mm512_set1_pd(t.n - 1.0);
    const __m512d B0a = _mm512_set1_pd(k.B0a), B0b = _mm512_set1_pd(k.B0b);
    const __m512d KB0a = _mm512_set1_pd(k.KB0a), KB0b = _mm512_set1_pd(k.KB0b), tol = _mm512_set1_pd(k.tol);
    __mmask8 active = lanes, scalar = 0, converged = 0;
    for (int it = 1; it <= 50 && active; ++it) {
        // phase_volumes_.contains(p): p >= x_min && p < x_max; else the scalar solve's closed form
        const __mmask8 inside = _mm512_cmp_pd_mask(p, x_min, _CMP_GE_OQ) & _mm512_cmp_pd_mask(p, x_max, _CMP_LT_OQ);
        scalar |= active & static_cast<__mmask8>(~inside);
        active &= inside;
        if (!active) break;
        // HermiteTable::interval: u = (x - x_min) * inv_h; kf = floor(u); kf >= n -> n - 1; t = u - kf
        const __m512d u = _mm512_mul_pd(_mm512_sub_pd(p, x_min), inv_h);
        __m512d kf = _mm512_roundscale_pd(u, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
        kf = _mm512_mask_mov_pd(kf, _mm512_cmp_pd_mask(kf, n, _CMP_GE_OQ), n_last);
        const __m512d tt = _mm512_sub_pd(u, kf);
        // 8 coefficients per interval (M = 2); lanes not active read interval 0
        const __m512i idx = _mm512_maskz_slli_epi64(active, _mm512_cvttpd_epi64(kf), 3);
        __m512d c[8];
        for (int j = 0; j < 8; ++j) c[j] = _mm512_i64gather_pd(idx, t.coef + j, 8);
        // horner: c0 + t * (c1 + t * (c2 + t * c3))
        const __m512d Va = _mm512_add_pd(
            c[0], _mm512_mul_pd(tt, _mm512_add_pd(c[1], _mm512_mul_pd(tt, _mm512_add_pd(c[2], _mm512_mul_pd(tt, c[3]))))));
        const __m512d Vb = _mm512_add_pd(
            c[4], _mm512_mul_pd(tt, _mm512_add_pd(c[5], _mm512_mul_pd(tt, _mm512_add_pd(c[6], _mm512_mul_pd(tt, c[7]))))));
        // Murnaghan bulk_modulus: K0' * B0 * (p / B0 + 1)
        const __m512d Ka = _mm512_mul_pd(KB0a, _mm512_add_pd(_mm512_div_pd(p, B0a), one));
        const __m512d Kb = _mm512_mul_pd(KB0b, _mm512_add_pd(_mm512_div_pd(p, B0b), one));
        // f = w0 * Va + w1 * Vb - V;  df = -(w0 * Va / Ka + w1 * Vb / Kb)
        const __m512d a = _mm512_mul_pd(w0, Va), b = _mm512_mul_pd(w1, Vb);
        const __m512d f = _mm512_sub_pd(_mm512_add_pd(a, b), V);
        const __m512d df = _mm512_xor_pd(_mm512_add_pd(_mm512_div_pd(a, Ka), _mm512_div_pd(b, Kb)), sign);
        // p_new = p - f / df; !(p_new > p_min): p_new = 0.5 * (p + p_min), clamped
        __m512d p_new = _mm512_sub_pd(p, _mm512_div_pd(f, df));
        const __mmask8 clamped = static_cast<__mmask8>(~_mm512_cmp_pd_mask(p_new, p_min, _CMP_GT_OQ));
        p_new = _mm512_mask_mov_pd(p_new, clamped, _mm512_mul_pd(half, _mm512_add_pd(p, p_min)));
        // step = |p_new - p|; p = p_new; !clamped && step <= 1e-6 scale: converged
        const __m512d step = _mm512_andnot_pd(sign, _mm512_sub_pd(p_new, p));
        p = _mm512_mask_mov_pd(p, active, p_new);
        const __mmask8 done = active & static_cast<__mmask8>(~clamped) & _mm512_cmp_pd_mask(step, tol, _CMP_LE_OQ);
        converged |= done;
        active &= static_cast<__mmask8>(~done);
    }
    alignas(64) double out[8];
    _mm512_store_pd(out, p);
    for (unsigned l = 0; l < count; ++l) {
        p_out[l] = out[l];
        status[l] = (scalar >> l) & 1u      ? MixtureLane::kScalar
                    : (converged >> l) & 1u ? MixtureLane::kConverged
                                            : MixtureLane::kFailed;  // 50 steps, as the scalar solve
    }
}

} // namespace
#endif

void mixture_pressure_batch(const MixturePhase& parent, const MixturePhase& product,
                            const numerics::HermiteTable<2>::View& volumes, std::size_t count, const double* V,
                            const double* lambda, const double* p_start, double* p_out, MixtureLane* status) {
#ifdef SHOCKDEM_MIXTURE_AVX512
    const double p_min = std::max(parent.p_min_Pa, product.p_min_Pa);
    const double scale = std::max(parent.B0_Pa, product.B0_Pa);
    const Consts k{p_min,
                   0.5 * p_min,
                   1.0e-6 * scale,
                   parent.B0_Pa,
                   product.B0_Pa,
                   parent.curve.K0_prime * parent.B0_Pa,
                   product.curve.K0_prime * product.B0_Pa};
    for (std::size_t e = 0; e < count; e += 8) {
        const unsigned c = static_cast<unsigned>(std::min<std::size_t>(8, count - e));
        batch8(k, volumes, c, V + e, lambda + e, p_start + e, p_out + e, status + e);
    }
#else
    (void)parent, (void)product, (void)volumes, (void)V, (void)lambda, (void)p_start, (void)p_out;
    for (std::size_t e = 0; e < count; ++e) status[e] = MixtureLane::kScalar;
#endif
}

} // namespace shockdem::thermo
