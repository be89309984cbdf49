#pragma once
// Cell-list pair search: every pair i < j closer than r_i + r_j + extra (minimum image in a periodic y), in
// O(N). Cells are at least as large as the largest cutoff; with fewer than three cells across the y period
// every y cell is visited once (so no pair is found twice through two images).
#include "core/error.hpp"
#include "dem/box.hpp"
#include "dem/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <limits>
#include <vector>

namespace shockdem::dem {

template <class Visit>  // visit(i, j, dx, dy) with dx, dy = x_j - x_i (minimum image)
void for_each_close_pair(const Particles& p, const Box& box, double extra, Visit&& visit) {
    const std::size_t n = p.size();
    if (n < 2) return;
    double xmin = p.x[0], xmax = p.x[0], ymin = p.y[0], ymax = p.y[0], rmax = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        xmin = std::min(xmin, p.x[i]);
        xmax = std::max(xmax, p.x[i]);
        ymin = std::min(ymin, p.y[i]);
        ymax = std::max(ymax, p.y[i]);
        rmax = std::max(rmax, p.radius[i]);
        if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i])) xmax = std::numeric_limits<double>::infinity();
    }
    const double cut = 2.0 * rmax + extra;
    // A diverged state (NaN, or elements flung across kilometres within one step) would make the cell grid
    // below undefined or exhaust memory before the run's watchdog sees it: stop here, as the run's failure.
    const double cells_x = (xmax - xmin) / cut, cells_y = (ymax - ymin) / cut;
    if (!std::isfinite(cells_x) || !std::isfinite(cells_y) || !(cut > 0.0) ||
        cells_x * std::max(1.0, box.periodic_y ? 1.0 : cells_y) > 16.0 * static_cast<double>(n) + 1.0e6)
        throw SolverError(fmt::format("contact search: the elements spread over x in [{:g}, {:g}] m, y in [{:g}, {:g}] m "
                                      "({} elements): the run diverged",
                                      xmin, xmax, ymin, ymax, n));
    const long ncx = std::max(1L, static_cast<long>(std::floor(cells_x)) + 1);
    const bool per = box.periodic_y;
    const double y0 = per ? box.y_lo : ymin;
    const double Ly = per ? box.Ly() : (ymax - ymin);
    const long ncy = per ? std::max(1L, static_cast<long>(std::floor(Ly / cut)))
                         : std::max(1L, static_cast<long>(std::floor(Ly / cut)) + 1);
    const double csx = cut, csy = per ? Ly / static_cast<double>(ncy) : cut;
    std::vector<std::uint32_t> cell_of(n), start(static_cast<std::size_t>(ncx * ncy) + 1, 0), order(n);
    for (std::size_t i = 0; i < n; ++i) {
        const long cx = std::clamp(static_cast<long>((p.x[i] - xmin) / csx), 0L, ncx - 1);
        const long cy = std::clamp(static_cast<long>((p.y[i] - y0) / csy), 0L, ncy - 1);
        cell_of[i] = static_cast<std::uint32_t>(cx * ncy + cy);
        ++start[cell_of[i] + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    {
        std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
    }
    // y offsets to visit
    std::vector<long> ys;
    const bool all_y = per && ncy < 3;
    for (std::size_t i = 0; i < n; ++i) {
        const long cx = static_cast<long>(cell_of[i]) / ncy, cy = static_cast<long>(cell_of[i]) % ncy;
        ys.clear();
        if (all_y) {
            for (long k = 0; k < ncy; ++k) ys.push_back(k);
        } else {
            for (long d = -1; d <= 1; ++d) {
                long k = cy + d;
                if (per) k = (k + ncy) % ncy;
                else if (k < 0 || k >= ncy) continue;
                ys.push_back(k);
            }
        }
        for (long ex = std::max(0L, cx - 1); ex <= std::min(ncx - 1, cx + 1); ++ex) {
            for (long ey : ys) {
                const std::size_t c = static_cast<std::size_t>(ex * ncy + ey);
                for (std::uint32_t q = start[c]; q < start[c + 1]; ++q) {
                    const std::uint32_t j = order[q];
                    if (j <= i) continue;
                    const double dx = p.x[j] - p.x[i];
                    const double dy = box.min_image_dy(p.y[j] - p.y[i]);
                    const double rc = p.radius[i] + p.radius[j] + extra;
                    if (dx * dx + dy * dy < rc * rc) visit(static_cast<std::uint32_t>(i), j, dx, dy);
                }
            }
        }
    }
}

} // namespace shockdem::dem
