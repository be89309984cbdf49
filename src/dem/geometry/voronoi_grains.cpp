#include "dem/geometry/voronoi_grains.hpp"

#include "core/error.hpp"

#include <cmath>
#include <limits>

namespace shockdem::dem {

VoronoiGrains random_voronoi_grains(double length, double width, std::size_t count, std::uint64_t seed,
                                    double fixed_angle_deg) {
    if (count == 0) throw InputError("grains: the number of grains must be at least 1");
    if (!(length > 0) || !(width > 0)) throw InputError("grains: the model rectangle must have positive sides");
    VoronoiGrains g;
    g.length = length;
    g.width = width;
    SeededUniform u(seed);
    for (std::size_t k = 0; k < count; ++k) {
        // Draw order fixed (x, y, angle per grain) so a fixed angle does not change the seed positions.
        const double x = u.next() * length, y = u.next() * width, a = u.next() * 60.0;
        g.seed_x.push_back(x);
        g.seed_y.push_back(y);
        g.angle_deg.push_back(fixed_angle_deg >= 0.0 ? fixed_angle_deg : a);
    }
    return g;
}

std::size_t VoronoiGrains::nearest(double x, double y, double* image_shift) const {
    double best = std::numeric_limits<double>::infinity();
    std::size_t k_best = 0;
    double s_best = 0.0;
    for (std::size_t k = 0; k < size(); ++k) {
        const double dx = x - seed_x[k];
        for (const double s : {0.0, width, -width}) {
            const double dy = y - (seed_y[k] + s);
            const double d2 = dx * dx + dy * dy;
            if (d2 < best) {
                best = d2;
                k_best = k;
                s_best = s;
            }
        }
    }
    if (image_shift) *image_shift = s_best;
    return k_best;
}

double VoronoiGrains::distance_to_boundary(double x, double y, std::size_t k, double shift) const {
    const double sx = seed_x[k], sy = seed_y[k] + shift;
    const double own = (x - sx) * (x - sx) + (y - sy) * (y - sy);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < size(); ++j)
        for (const double s : {0.0, width, -width}) {
            const double ox = seed_x[j], oy = seed_y[j] + s + shift;
            if (j == k && s == 0.0) continue;
            const double sep = std::hypot(ox - sx, oy - sy);
            if (!(sep > 0)) continue;
            const double other = (x - ox) * (x - ox) + (y - oy) * (y - oy);
            best = std::min(best, (other - own) / (2.0 * sep));
        }
    return best;
}

} // namespace shockdem::dem
