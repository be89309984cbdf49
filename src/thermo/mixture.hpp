#pragma once
// Two-phase mixture at a shared pressure and temperature (spec §3, local equilibrium):
//   V(p, lambda) = (1 - lambda) V_parent(p) + lambda V_product(p),   lambda = product mass fraction.
// The DEM calls mixture_pressure() once per element per step, so it is header-only, allocation-free and
// exception-free on the hot path (status code instead).
//
// Method: V(p) is a sum of convex, decreasing functions of p, so Newton's method from any point inside the
// domain never overshoots the root from the left and, after at most one step, approaches it monotonically.
// The start is each phase's exact inverse at its share of the volume, which is exact for lambda = 0 or 1;
// two or three Newton steps then reach round-off. A step that would leave the domain p > -B0 is halved
// towards the domain edge instead (the safeguard).
#include "thermo/murnaghan.hpp"

#include <algorithm>
#include <cmath>

namespace shockdem::thermo {

struct MixturePressureResult {
    double p_Pa = 0.0;
    int iterations = 0;
    bool converged = false;
};

inline MixturePressureResult mixture_pressure(const MurnaghanEos& parent, const MurnaghanEos& product,
                                              double V_m3_kg, double lambda) {
    MixturePressureResult r;
    if (!(V_m3_kg > 0.0) || !(lambda >= 0.0 && lambda <= 1.0)) return r;
    const double w0 = 1.0 - lambda;
    const double w1 = lambda;
    if (w1 == 0.0) return {parent.pressure(V_m3_kg), 0, true};
    if (w0 == 0.0) return {product.pressure(V_m3_kg), 0, true};
    // Domain: both volumes finite.
    const double p_min = std::max(-parent.B0_Pa, -product.B0_Pa);
    // Start: scale V to each phase's reference volume and invert exactly, then weight.
    const double V0mix = w0 * parent.V0_m3_kg + w1 * product.V0_m3_kg;
    const double ratio = V_m3_kg / V0mix;
    double p = w0 * parent.pressure_at_ratio(ratio) + w1 * product.pressure_at_ratio(ratio);
    if (!(p > p_min)) p = 0.5 * (p_min + std::max(0.0, p_min + 1.0));
    const double scale = std::max(parent.B0_Pa, product.B0_Pa);
    for (int it = 1; it <= 50; ++it) {
        const double xa = p / parent.B0_Pa + 1.0;
        const double xb = p / product.B0_Pa + 1.0;
        const double Va = parent.V0_m3_kg * std::pow(xa, -1.0 / parent.beta);
        const double Vb = product.V0_m3_kg * std::pow(xb, -1.0 / product.beta);
        const double f = w0 * Va + w1 * Vb - V_m3_kg;
        const double df = -(w0 * Va / (parent.beta * parent.B0_Pa * xa) + w1 * Vb / (product.beta * product.B0_Pa * xb));
        double p_new = p - f / df;
        if (!(p_new > p_min)) p_new = 0.5 * (p + p_min);  // safeguard: stay inside the domain
        const double step = std::abs(p_new - p);
        p = p_new;
        if (step <= 1.0e-14 * (std::abs(p) + scale)) return {p, it, true};
    }
    r.p_Pa = p;
    r.iterations = 50;
    return r;
}

// Mixture volume at a given pressure, the forward map of mixture_pressure().
inline double mixture_volume(const MurnaghanEos& parent, const MurnaghanEos& product, double p_Pa, double lambda) {
    return (1.0 - lambda) * parent.volume(p_Pa) + lambda * product.volume(p_Pa);
}

} // namespace shockdem::thermo
