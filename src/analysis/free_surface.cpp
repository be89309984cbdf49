#include "analysis/free_surface.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <limits>

namespace shockdem::analysis {

FreeSurfaceProbe::FreeSurfaceProbe(const dem::Particles& p, std::int32_t body, double half_width_m) {
    double x_max = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.body[i] == body) x_max = std::max(x_max, p.x[i]);
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.body[i] == body && p.x[i] >= x_max - half_width_m) {
            layer_.push_back(static_cast<std::uint32_t>(i));
            ids_.push_back(p.id[i]);
        }
}

FreeSurfaceSample FreeSurfaceProbe::sample(const dem::Particles& p, double t_s) const {
    FreeSurfaceSample s;
    s.t_s = t_s;
    double m = 0.0, mu = 0.0, x = 0.0;
    for (std::size_t k = 0; k < layer_.size(); ++k) {
        const std::uint32_t i = layer_[k];
        if (i >= p.size() || p.id[i] != ids_[k])
            throw SolverError("free-surface probe: the face's elements moved in storage (ids no longer in their slots)");
        m += p.mass[i];
        mu += p.mass[i] * p.vx[i];
        x += p.x[i];
    }
    if (layer_.empty() || !(m > 0.0)) return s;
    s.u_m_s = mu / m;
    s.x_m = x / static_cast<double>(layer_.size());
    return s;
}

} // namespace shockdem::analysis
