#include "dem/geometry/voronoi_grains.hpp"

#include "core/error.hpp"

#include <algorithm>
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

namespace {
// Distance from q = (x, y) to the bisector between the seed image s (own = |q - s|^2) and another image o:
// (|q - o|^2 - own) / (2 |o - s|); +inf for an image on top of s (no bisector).
double bisector_distance(double x, double y, double sx, double sy, double own, double ox, double oy) {
    const double sep = std::hypot(ox - sx, oy - sy);
    if (!(sep > 0)) return std::numeric_limits<double>::infinity();
    const double other = (x - ox) * (x - ox) + (y - oy) * (y - oy);
    return (other - own) / (2.0 * sep);
}
} // namespace

double VoronoiGrains::distance_to_boundary(double x, double y, std::size_t k, double shift) const {
    const double sx = seed_x[k], sy = seed_y[k] + shift;
    const double own = (x - sx) * (x - sx) + (y - sy) * (y - sy);
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < size(); ++j)
        for (const double s : {0.0, width, -width}) {
            if (j == k && s == 0.0) continue;
            best = std::min(best, bisector_distance(x, y, sx, sy, own, seed_x[j], seed_y[j] + s + shift));
        }
    return best;
}

GrainLocator::GrainLocator(const VoronoiGrains& g) : g_(&g), shifts_{0.0, g.width, -g.width} {
    const std::size_t n = g.size();
    // Cells of half a grain: a query looks at a few rings holding about a dozen images in all.
    cell_ = std::max(0.5 * std::sqrt(g.length * g.width / static_cast<double>(std::max<std::size_t>(n, 1))), 1e-3 * g.width);
    y0_ = -g.width;
    nx_ = static_cast<long>(std::floor(g.length / cell_)) + 1;
    ny_ = static_cast<long>(std::floor(3.0 * g.width / cell_)) + 1;
    auto cell_of = [&](double x, double y) {
        const long cx = std::clamp(static_cast<long>(std::floor(x / cell_)), 0L, nx_ - 1);
        const long cy = std::clamp(static_cast<long>(std::floor((y - y0_) / cell_)), 0L, ny_ - 1);
        return static_cast<std::size_t>(cx * ny_ + cy);
    };
    start_.assign(static_cast<std::size_t>(nx_ * ny_) + 1, 0);
    std::vector<Image> all;
    for (std::size_t k = 0; k < n; ++k)
        for (std::uint32_t s = 0; s < 3; ++s) {
            const Image im{g.seed_x[k], g.seed_y[k] + shifts_[s], static_cast<std::uint32_t>(k), s};
            all.push_back(im);
            ++start_[cell_of(im.x, im.y) + 1];
        }
    for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    images_.resize(all.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (const Image& im : all) images_[fill[cell_of(im.x, im.y)]++] = im;
}

long GrainLocator::max_ring(double x, double y) const {
    const long cx = static_cast<long>(std::floor(x / cell_)), cy = static_cast<long>(std::floor((y - y0_) / cell_));
    return std::max({std::abs(cx), std::abs(cx - (nx_ - 1)), std::abs(cy), std::abs(cy - (ny_ - 1))});
}

template <class F>
void GrainLocator::for_each_in_ring(double x, double y, long m, F&& f) const {
    const long cx = static_cast<long>(std::floor(x / cell_)), cy = static_cast<long>(std::floor((y - y0_) / cell_));
    auto visit_cell = [&](long ex, long ey) {
        if (ex < 0 || ex >= nx_ || ey < 0 || ey >= ny_) return;
        const std::size_t c = static_cast<std::size_t>(ex * ny_ + ey);
        for (std::uint32_t q = start_[c]; q < start_[c + 1]; ++q) f(images_[q]);
    };
    if (m == 0) {
        visit_cell(cx, cy);
        return;
    }
    for (long ey = std::max(0L, cy - m); ey <= std::min(ny_ - 1, cy + m); ++ey) {
        if (ey == cy - m || ey == cy + m) {
            for (long ex = std::max(0L, cx - m); ex <= std::min(nx_ - 1, cx + m); ++ex) visit_cell(ex, ey);
        } else {
            visit_cell(cx - m, ey);
            visit_cell(cx + m, ey);
        }
    }
}

namespace {
// The images in ring m lie in cells m apart from the query's in x or y, so at least (m - 1) cell from it (less
// 1e-6 cell for the rounding of the cell assignments, whose error is ~1e-16 of the coordinates).
double ring_distance(long m, double cell) { return (static_cast<double>(m) - 1.0 - 1e-6) * cell; }
} // namespace

std::size_t GrainLocator::nearest(double x, double y, double* image_shift) const {
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t k_best = 0, s_best = 0;
    bool found = false;
    const long last = max_ring(x, y);
    for (long m = 0; m <= last; ++m) {
        const double lb = ring_distance(m, cell_);
        if (found && m >= 2 && lb * lb * (1.0 - 1e-9) > best) break;
        for_each_in_ring(x, y, m, [&](const Image& im) {
            // VoronoiGrains::nearest's arithmetic; ties go to the lower (grain, image) as in its loop order.
            const double dx = x - im.x;
            const double dy = y - im.y;
            const double d2 = dx * dx + dy * dy;
            if (!found || d2 < best || (d2 == best && (im.grain < k_best || (im.grain == k_best && im.s < s_best)))) {
                best = d2;
                k_best = im.grain;
                s_best = im.s;
                found = true;
            }
        });
    }
    if (image_shift) *image_shift = shifts_[s_best];
    return k_best;
}

double GrainLocator::distance_to_boundary(double x, double y, std::size_t k, double shift) const {
    const double sx = g_->seed_x[k], sy = g_->seed_y[k] + shift;
    const double own = (x - sx) * (x - sx) + (y - sy) * (y - sy);
    // The bisector with an image o is at (|q - o|^2 - |q - s|^2) / (2 |o - s|) >= (|q - o| - a) / 2 (a = |q - s|,
    // |o - s| <= |q - o| + a); its rounding, a few 1e-16 of (|q - o| + a)^2 / |o - s| with |o - s| >= |q - o| - a
    // (and of the value), is covered by margins of 1e-12.
    const double a = std::sqrt(own) * (1.0 + 1e-12);
    double best = std::numeric_limits<double>::infinity();
    const double qy = y - shift;  // the images are searched unshifted; the values use the shifted ones
    const long last = max_ring(x, qy);
    for (long m = 0; m <= last; ++m) {
        const double near = ring_distance(m, cell_);  // |q - o| >= near in ring m and beyond
        if (m >= 2 && near > a) {
            // (D - a) / 2 - 1e-12 (D + a)^2 / (D - a) grows with D = |q - o|: its value at D = near bounds every
            // image of this ring and beyond.
            const double lb = 0.5 * (near - a) * (1.0 - 1e-12) - 1e-12 * (near + a) * (near + a) / (near - a);
            if (lb > best) break;
        }
        for_each_in_ring(x, qy, m, [&](const Image& im) {
            // VoronoiGrains::distance_to_boundary's terms (the image's y shifted as it shifts them).
            const double s = shifts_[im.s];
            if (im.grain == k && s == 0.0) return;
            best = std::min(best, bisector_distance(x, y, sx, sy, own, im.x, g_->seed_y[im.grain] + s + shift));
        });
    }
    return best;
}

} // namespace shockdem::dem
