#include "analysis/profile.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace shockdem::analysis {

Profile bin_along_x(const ElementColumns& e, double bin_m, double time_s, std::span<const bool> include) {
    if (!(bin_m > 0.0)) throw std::invalid_argument("bin_along_x: bin width must be positive");
    const std::size_t n = e.x.size();
    Profile p;
    p.time_s = time_s;
    const bool has_lambda = !e.lambda.empty(), has_T = !e.temperature.empty();
    if ((has_lambda && e.lambda.size() != n) || (has_T && e.temperature.size() != n))
        throw std::invalid_argument("bin_along_x: lambda / temperature must have one value per element (or none)");
    auto used = [&](std::size_t i) { return include.empty() || include[i]; };
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < n; ++i)
        if (used(i)) {
            lo = std::min(lo, e.x[i]);
            hi = std::max(hi, e.x[i]);
        }
    if (!(hi >= lo)) return p;
    // A non-finite position (a diverged or corrupted state) would make the bin index below wrap around and write
    // out of bounds; too many bins would exhaust memory. Both are failures of the run, not of the binning.
    for (std::size_t i = 0; i < n; ++i)
        if (used(i) && !std::isfinite(e.x[i]))
            throw SolverError(fmt::format("profile: element {} has x = {} (the state diverged)", i, e.x[i]));
    if ((hi - lo) / bin_m > 1.0e8)
        throw SolverError(fmt::format("profile: {:.3g} bins of {:g} m over [{:g}, {:g}] m; at most 1e8", (hi - lo) / bin_m,
                                      bin_m, lo, hi));
    const long long first = static_cast<long long>(std::floor(lo / bin_m));
    const long long last = static_cast<long long>(std::floor(hi / bin_m));
    const std::size_t nb = static_cast<std::size_t>(last - first + 1);
    std::vector<double> m(nb, 0.0), mv(nb, 0.0), s(nb, 0.0), rho(nb, 0.0), pr(nb, 0.0), ml(nb, 0.0), mT(nb, 0.0);
    p.count.assign(nb, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        if (!used(i)) continue;
        const std::size_t b = static_cast<std::size_t>(static_cast<long long>(std::floor(e.x[i] / bin_m)) - first);
        p.count[b] += 1.0;
        m[b] += e.mass[i];
        mv[b] += e.mass[i] * e.vx[i];
        s[b] += e.sigma_xx[i];
        rho[b] += e.density[i];
        pr[b] += e.pressure[i];
        if (has_lambda) ml[b] += e.mass[i] * e.lambda[i];
        if (has_T) mT[b] += e.mass[i] * e.temperature[i];
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    p.x_m.resize(nb);
    p.up_m_s.resize(nb);
    p.sigma_xx_Pa.resize(nb);
    p.density_kg_m3.resize(nb);
    p.pressure_Pa.resize(nb);
    p.lambda.resize(nb);
    p.temperature_K.resize(nb);
    for (std::size_t b = 0; b < nb; ++b) {
        p.x_m[b] = (static_cast<double>(first + static_cast<long long>(b)) + 0.5) * bin_m;
        const double c = p.count[b];
        p.up_m_s[b] = c > 0 ? mv[b] / m[b] : nan;
        p.sigma_xx_Pa[b] = c > 0 ? s[b] / c : nan;
        p.density_kg_m3[b] = c > 0 ? rho[b] / c : nan;
        p.pressure_Pa[b] = c > 0 ? pr[b] / c : nan;
        p.lambda[b] = c > 0 && has_lambda ? ml[b] / m[b] : nan;
        p.temperature_K[b] = c > 0 && has_T ? mT[b] / m[b] : nan;
    }
    return p;
}

} // namespace shockdem::analysis
