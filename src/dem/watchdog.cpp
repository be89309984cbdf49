#include "dem/watchdog.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace shockdem::dem {

StabilityWatchdog::StabilityWatchdog(const Simulation& sim, double end_time_s) {
    const auto& p = sim.particles();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double x : p.x) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
    }
    if (const Domain* d = sim.domain()) {  // the whole model's extent (collective)
        lo = d->min_over_processes(lo);
        hi = d->max_over_processes(hi);
    }
    const double margin = (hi - lo) + sim.wave_speed() * end_time_s;
    x_lo_ = lo - margin;
    x_hi_ = hi + margin;
    const Totals t = sim.totals();
    energy0_ = t.energy();
    scale0_ = t.kinetic + std::abs(t.potential) + std::abs(t.dissipated) + std::abs(t.piston_work) + std::abs(t.model_work) +
              std::abs(t.thermal_work);
}

void StabilityWatchdog::fail(const Simulation& sim, std::size_t i, const std::string& what) const {
    const auto& p = sim.particles();
    throw SolverError(fmt::format("run diverged at step {} (t = {:.6g} us): element id {} (body {}) {}; the output up to "
                                  "the last snapshot is kept",
                                  sim.step_index(), sim.time() * 1e6, p.id[i], p.body[i], what));
}

void StabilityWatchdog::check_state(const Simulation& sim) const {
    const auto& p = sim.particles();
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || !std::isfinite(p.vx[i]) || !std::isfinite(p.vy[i]))
            fail(sim, i, fmt::format("has a non-finite position or velocity (x = {:g} m, vx = {:g} m/s)", p.x[i], p.vx[i]));
        if (p.x[i] < x_lo_ || p.x[i] > x_hi_)
            fail(sim, i, fmt::format("left the box: x = {:g} m outside [{:g}, {:g}] m (the bodies' extent widened by "
                                     "itself plus c_L * end_time)",
                                     p.x[i], x_lo_, x_hi_));
    }
}

void StabilityWatchdog::check_energy(const Simulation& sim, const Totals& now) const {
    const double scale = std::max(scale0_, now.kinetic + std::abs(now.potential) + std::abs(now.dissipated) +
                                               std::abs(now.piston_work) + std::abs(now.model_work) +
                                               std::abs(now.thermal_work));
    const double drift = now.energy() - energy0_;
    if (std::isfinite(drift) && std::abs(drift) <= 0.5 * scale + 1e-300) return;
    // Name the fastest element: where a runaway starts.
    const auto& p = sim.particles();
    std::size_t worst = 0;
    double v2max = -1.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double v2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
        if (!(v2 <= v2max)) {
            v2max = v2;
            worst = i;
            if (!std::isfinite(v2)) break;
        }
    }
    fail(sim, worst, fmt::format("is the fastest ({:g} m/s) when the conserved energy drifted by {:g} J of a scale of {:g} J",
                                 std::sqrt(v2max), drift, scale));
}

} // namespace shockdem::dem
