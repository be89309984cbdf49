#pragma once
// The bond pass of the default law (a ForceTable lookup, no lambda mixing) in AVX-512: eight bonds per
// instruction, the same IEEE operations in the same order as the scalar pair_pass (force_pass.hpp), so the
// same bits. The rules that keep the bits (tests/dem/test_simd_kernels.cpp checks them lane by lane):
//   - no fused multiply-add: the file is compiled with -ffp-contract=off (an FMA rounds once, not twice);
//   - selects, not arithmetic shortcuts: the scalar `dy -= c ? L : 0.0` adds a zero where c is false, which
//     turns -0 into +0; the kernel adds the same zero;
//   - min / max with the operand order of std::min / std::max (NaN takes the table's low row, as in psi()).
// Which kernel runs is decided once from the CPU (`__builtin_cpu_supports`); `set_simd_enabled(false)` forces
// the scalar pass (benchmarks compare the two; results are the same either way).
//
// Why intrinsics and not xsimd: Debian 12's xsimd (8.1) has no widening load of 32-bit pair indices into 64-bit
// gather indices nor a double -> int32 conversion, the two operations the kernel is built around.
#include "dem/bond_law.hpp"
#include "dem/force_pass.hpp"
#include "dem/kick_drift.hpp"

#include <cstddef>
#include <cstdint>

namespace shockdem::dem::detail {

// One bond list's pass, as pair_pass<false, Damping, Conduction> with psi = the table: forces (and damping power /
// heat flow with their terms) of pairs [0, npairs). l0_u > 0: one radius (q = r2 * inv_l0sq_u), else l0 = r_i + r_j.
// mixed_psi != nullptr: the law mixes phases by lambda (UniaxialTabulatedBond::psi(q, lam), lam = the pair's mean):
// lam == 0 reads `table` (the parent's), lam >= 1 `product` (the same grid), and a lane in between interpolates its
// lambda stack in the kernel where `stack` describes it (UniaxialTabulatedBond::mixed_psi's operations), else calls
// mixed_psi(law, q, lam), the law's own code compiled with the scalar pass.
struct LambdaStackView {
    std::size_t intervals = 0;           // n of bracket_lambda; 0: no stack given (the kernel calls mixed_psi)
    const double* const* node = nullptr;  // the coefficients of node k's force table, k = 0 .. intervals
    ForceTable::View interior{};          // the interior nodes' grid (c unused); nodes 0 and `intervals` on `table`'s
};
struct BondPassArgs {
    std::size_t npairs;
    const std::uint32_t *I, *J;
    const double* damping;
    double l0_u, inv_l0sq_u, conductance;
    ForceTable::View table;
    PairPassState state;
    PairPassOut out;
    ForceTable::View product{};
    double (*mixed_psi)(const void* law, double q, double lam) = nullptr;
    const void* law = nullptr;
    LambdaStackView stack{};
};

// The strain products (strain.hpp) of bonds [lo, hi): quad[4 e ..], s2[e]; the same operations as strain_products().
struct StrainPassArgs {
    const std::uint32_t *I, *J;
    const double *x, *y;
    double L, halfL;  // y period and half of it; (0, inf) when y is not periodic
    const double *ref_dx, *ref_dy;
    double *quad, *s2;
};
void strain_pass_avx512(const StrainPassArgs& a, std::size_t lo, std::size_t hi);

// True when this CPU runs the AVX-512 kernel and it is enabled.
bool simd_bond_pass_available();
// Enables or disables the SIMD kernels for the process, the coupling's batched mixture Newton (thermo/mixture_batch.hpp)
// with them (default: enabled where the CPU has them).
void set_simd_enabled(bool on);
// The name of the kernel in use: "avx512" or "scalar" (benchmarks print it).
const char* simd_kernel_name();

// Steps 1 + 2 of velocity Verlet over elements [lo, hi) (kick_drift.hpp's loop, the same operations): half kick
// with f(t) (Fused: after the previous step's closing half kick), drift, y wrap (L = 0: no wrap). Returns the
// largest |v|^2. Only call when simd_bond_pass_available().
template <bool Fused>
double kick_drift_avx512(const KickDriftArgs& k, std::size_t lo, std::size_t hi);

// The model-work ledger's pair change (model_work.cpp: the pair's energy and force at the new and the seen radii and
// lambda, at fixed positions, and the kick term) for eight pairs at a time, from a PairEnergyTable's coefficients.
struct LedgerPairArgs {
    const double *x, *y, *vx, *vy, *rad, *rad_seen, *lam, *lam_seen;
    const std::uint32_t *pi, *pj;  // the pair list's first and second elements
    bool periodic;
    double Ly;
    double h, hdt;  // thickness, dt / 2
    const double* table;  // PairEnergyTable: per node, per interval 8 coefficients (energy cubic, force cubic)
    double q_min, inv_dq, n;
    std::size_t nodes, intervals;
};
// For k < count, pair b = sel[k]: out[k] = the scalar pair change, or fallback[k] = 1 where a q off the table's grid
// needs the law itself (the caller's scalar code). compression_only: a contact (out of touch: no energy, no force).
// Only call when simd_bond_pass_available().
void ledger_pairs_avx512(const LedgerPairArgs& a, bool compression_only, const std::uint32_t* sel, std::size_t count,
                         double* out, std::uint8_t* fallback);

// The AVX-512 bond pass as an orphaned `omp for ... nowait` (shares the work inside a parallel region, serial
// outside; the caller's barrier makes its results visible to the gather).
// Only call when simd_bond_pass_available().
template <class Damping, class Conduction>
void bond_pass_avx512(const BondPassArgs& a);

} // namespace shockdem::dem::detail
