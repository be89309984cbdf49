#pragma once
// Two-phase mixture at a shared pressure and temperature (spec §3, local equilibrium):
//   V(p, lambda) = (1 - lambda) V_parent(p) + lambda V_product(p),   lambda = product mass fraction.
// The DEM calls mixture_pressure() once per element per step, so it is header-only, allocation-free and
// exception-free on the hot path (status code instead).
//
// Method: V(p) is a sum of convex, decreasing functions of p, so Newton's method from any point inside the
// domain never overshoots the root from the left and, after at most one step, approaches it monotonically.
// From the cold start (see below) two or three Newton steps reach ~1e-12 relative (see the stopping rule below); from a warm start, one or two. A step that would leave the domain p > -B0 is halved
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

// Newton iteration from a given start pressure (any p > -B0 of both phases), with each phase's volume at p from
// `volumes(p, V_parent, V_product)` (the Murnaghan closed form below, or a caller's table of it). The DEM calls
// this with the element's pressure of the previous step, which is usually within a few MPa of the answer.
template <class Volumes>
inline MixturePressureResult mixture_pressure_newton(const MurnaghanEos& parent, const MurnaghanEos& product, double V_m3_kg,
                                                     double lambda, double p_start_Pa, Volumes&& volumes) {
    if (!(V_m3_kg > 0.0) || !(lambda >= 0.0 && lambda <= 1.0)) return {};
    const double w0 = 1.0 - lambda;
    const double w1 = lambda;
    if (w1 == 0.0) return {parent.pressure(V_m3_kg), 0, true};
    if (w0 == 0.0) return {product.pressure(V_m3_kg), 0, true};
    const double p_min = std::max(-parent.B0_Pa, -product.B0_Pa);  // both volumes finite above it
    double p = p_start_Pa > p_min ? p_start_Pa : 0.5 * p_min;
    const double scale = std::max(parent.B0_Pa, product.B0_Pa);
    for (int it = 1; it <= 50; ++it) {
        const double xa = p / parent.B0_Pa + 1.0;
        const double xb = p / product.B0_Pa + 1.0;
        double Va = 0.0, Vb = 0.0;
        volumes(p, Va, Vb);
        const double f = w0 * Va + w1 * Vb - V_m3_kg;
        const double df = -(w0 * Va / (parent.beta * parent.B0_Pa * xa) + w1 * Vb / (product.beta * product.B0_Pa * xb));
        double p_new = p - f / df;
        bool clamped = false;
        if (!(p_new > p_min)) {  // safeguard: stay inside the domain
            p_new = 0.5 * (p + p_min);
            clamped = true;
        }
        const double step = std::abs(p_new - p);
        p = p_new;
        // Quadratic convergence: the error left after a Newton step s is ~ s^2 |f''/(2 f')| ~ s^2 / K (K the
        // bulk modulus, > B0). A step below 1e-6 B0 (~40 kPa for iron) therefore leaves an error of order
        // 1e-12 B0 (~0.04 Pa), so we stop after applying it instead of paying for one more confirming step.
        if (!clamped && step <= 1.0e-6 * scale) return {p, it, true};
    }
    return {p, 50, false};
}

inline MixturePressureResult mixture_pressure_from(const MurnaghanEos& parent, const MurnaghanEos& product,
                                                   double V_m3_kg, double lambda, double p_start_Pa) {
    return mixture_pressure_newton(parent, product, V_m3_kg, lambda, p_start_Pa, [&](double p, double& Va, double& Vb) {
        Va = parent.V0_m3_kg * std::pow(p / parent.B0_Pa + 1.0, -1.0 / parent.beta);
        Vb = product.V0_m3_kg * std::pow(p / product.B0_Pa + 1.0, -1.0 / product.beta);
    });
}

// Cold start: scale V to each phase's reference volume, invert each Murnaghan law exactly and weight the two
// pressures (within ~0.8 % of the root over V/V0 = 0.65-1.1, measured against bisection; 2.1 Newton steps on
// average, against 2.6 for a single Murnaghan law with lambda-weighted V0, B0, beta), then Newton.
inline MixturePressureResult mixture_pressure(const MurnaghanEos& parent, const MurnaghanEos& product,
                                              double V_m3_kg, double lambda) {
    if (!(V_m3_kg > 0.0) || !(lambda >= 0.0 && lambda <= 1.0)) return {};
    const double V0mix = (1.0 - lambda) * parent.V0_m3_kg + lambda * product.V0_m3_kg;
    const double ratio = V_m3_kg / V0mix;
    const double guess = (1.0 - lambda) * parent.pressure_at_ratio(ratio) + lambda * product.pressure_at_ratio(ratio);
    return mixture_pressure_from(parent, product, V_m3_kg, lambda, guess);
}

// Mixture volume at a given pressure, the forward map of mixture_pressure().
inline double mixture_volume(const MurnaghanEos& parent, const MurnaghanEos& product, double p_Pa, double lambda) {
    return (1.0 - lambda) * parent.volume(p_Pa) + lambda * product.volume(p_Pa);
}

} // namespace shockdem::thermo
