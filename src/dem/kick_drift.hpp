#pragma once
// Steps 1 + 2 of velocity Verlet over elements [lo, hi) (simulation.hpp): half kick with f(t), drift, and (Fused:
// every step of an advance() call after its first) the previous step's closing half kick in front of it. Written as
// (v + hdt a) + hdt a, exactly what separate loops compute, so a run split at any step boundary is bit-identical to
// an unsplit one. The y wrap is two selects (L = 0 when y is not periodic; positions move much less than Ly per step).
// __restrict: the arrays are distinct, which lets the compiler vectorise the loop. Returns the largest |v|^2. The
// AVX-512 twin (simd_kernels.hpp) does the same operations.
#include <algorithm>
#include <cstddef>

namespace shockdem::dem::detail {

// The step's constants and the arrays, for this loop and its AVX-512 twin alike.
struct KickDriftArgs {
    double hdt, dt, L, ylo, yhi;
    const double *fx, *fy, *inv_mass;
    double *vx, *vy, *x, *y;
};

template <bool Fused>
double kick_drift(const KickDriftArgs& k, std::size_t lo, std::size_t hi, const double* __restrict fx,
                  const double* __restrict fy, const double* __restrict im, double* __restrict vx, double* __restrict vy,
                  double* __restrict x, double* __restrict y) {
    double vmax2 = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
        const double ax = fx[i] * im[i], ay = fy[i] * im[i];
        double ux = vx[i], uy = vy[i];
        if constexpr (Fused) {
            ux = ux + k.hdt * ax;
            uy = uy + k.hdt * ay;
        }
        ux = ux + k.hdt * ax;
        uy = uy + k.hdt * ay;
        vx[i] = ux;
        vy[i] = uy;
        vmax2 = std::max(vmax2, ux * ux + uy * uy);
        x[i] += k.dt * ux;
        double yy = y[i] + k.dt * uy;
        yy -= yy >= k.yhi ? k.L : 0.0;
        yy += yy < k.ylo ? k.L : 0.0;
        y[i] = yy;
    }
    return vmax2;
}

// The same over the arrays of `k` (passed on as __restrict parameters, which is what lets the loop vectorise).
template <bool Fused>
double kick_drift(const KickDriftArgs& k, std::size_t lo, std::size_t hi) {
    return kick_drift<Fused>(k, lo, hi, k.fx, k.fy, k.inv_mass, k.vx, k.vy, k.x, k.y);
}

} // namespace shockdem::dem::detail
