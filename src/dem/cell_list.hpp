#pragma once
// Cell-list pair search: every pair i < j closer than r_i + r_j + extra (minimum image in a periodic y), in
// O(N); CellGrid answers the same question per element (all neighbours of i), so a search can run in parallel. Cells are at least as large as the largest cutoff; with fewer than three cells across the y period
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

// The grid itself: built once (serially, O(N)), then queried per element, from any number of threads.
class CellGrid {
public:
    CellGrid(const Particles& p, const Box& box, double extra) : p_(p), box_(box), extra_(extra) { build(); }

    // visit(j, dx, dy) for every j != i (UpperOnly: every j > i) closer than r_i + r_j + extra, dx, dy = x_j - x_i
    // (minimum image), in a fixed order (cells x-major, then y, each cell in index order). Read-only: safe to call
    // concurrently.
    template <bool UpperOnly = false, class Visit>
    void for_each_neighbour(std::size_t i, Visit&& visit) const {
        const long cx = static_cast<long>(cell_of_[i]) / ncy_, cy = static_cast<long>(cell_of_[i]) % ncy_;
        long ys[3];
        int nys = 0;
        const bool all_y = per_ && ncy_ < 3;
        if (!all_y) {
            for (long d = -1; d <= 1; ++d) {
                long k = cy + d;
                if (per_) k = (k + ncy_) % ncy_;
                else if (k < 0 || k >= ncy_) continue;
                ys[nys++] = k;
            }
        }
        const double xi = p_.x[i], yi = p_.y[i], ri = p_.radius[i];
        for (long ex = std::max(0L, cx - 1); ex <= std::min(ncx_ - 1, cx + 1); ++ex) {
            const long ny = all_y ? ncy_ : nys;
            for (long q = 0; q < ny; ++q) {
                const long ey = all_y ? q : ys[q];
                const std::size_t c = static_cast<std::size_t>(ex * ncy_ + ey);
                for (std::uint32_t s = start_[c]; s < start_[c + 1]; ++s) {
                    const std::uint32_t j = order_[s];
                    if (UpperOnly ? j <= i : j == i) continue;
                    const double dx = p_.x[j] - xi;
                    const double dy = box_.min_image_dy(p_.y[j] - yi);
                    const double rc = ri + p_.radius[j] + extra_;
                    if (dx * dx + dy * dy < rc * rc) visit(j, dx, dy);
                }
            }
        }
    }

private:
    void build() {
        const Particles& p = p_;
        const Box& box = box_;
        const std::size_t n = p.size();
        double xmin = p.x[0], xmax = p.x[0], ymin = p.y[0], ymax = p.y[0], rmax = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            xmin = std::min(xmin, p.x[i]);
            xmax = std::max(xmax, p.x[i]);
            ymin = std::min(ymin, p.y[i]);
            ymax = std::max(ymax, p.y[i]);
            rmax = std::max(rmax, p.radius[i]);
            if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i])) xmax = std::numeric_limits<double>::infinity();
        }
        const double cut = 2.0 * rmax + extra_;
        // A diverged state (NaN, or elements flung across kilometres within one step) would make the cell grid
        // below undefined or exhaust memory before the run's watchdog sees it: stop here, as the run's failure.
        const double cells_x = (xmax - xmin) / cut, cells_y = (ymax - ymin) / cut;
        if (!std::isfinite(cells_x) || !std::isfinite(cells_y) || !(cut > 0.0) ||
            cells_x * std::max(1.0, box.periodic_y ? 1.0 : cells_y) > 16.0 * static_cast<double>(n) + 1.0e6)
            throw SolverError(fmt::format("contact search: the elements spread over x in [{:g}, {:g}] m, y in [{:g}, {:g}] m "
                                          "({} elements): the run diverged",
                                          xmin, xmax, ymin, ymax, n));
        ncx_ = std::max(1L, static_cast<long>(std::floor(cells_x)) + 1);
        per_ = box.periodic_y;
        const double y0 = per_ ? box.y_lo : ymin;
        const double Ly = per_ ? box.Ly() : (ymax - ymin);
        ncy_ = per_ ? std::max(1L, static_cast<long>(std::floor(Ly / cut)))
                    : std::max(1L, static_cast<long>(std::floor(Ly / cut)) + 1);
        const double csx = cut, csy = per_ ? Ly / static_cast<double>(ncy_) : cut;
        cell_of_.resize(n);
        start_.assign(static_cast<std::size_t>(ncx_ * ncy_) + 1, 0);
        order_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const long cx = std::clamp(static_cast<long>((p.x[i] - xmin) / csx), 0L, ncx_ - 1);
            const long cy = std::clamp(static_cast<long>((p.y[i] - y0) / csy), 0L, ncy_ - 1);
            cell_of_[i] = static_cast<std::uint32_t>(cx * ncy_ + cy);
            ++start_[cell_of_[i] + 1];
        }
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }

    const Particles& p_;
    const Box& box_;
    double extra_;
    long ncx_ = 1, ncy_ = 1;
    bool per_ = false;
    std::vector<std::uint32_t> cell_of_, start_, order_;
};

template <class Visit>  // visit(i, j, dx, dy) with dx, dy = x_j - x_i (minimum image)
void for_each_close_pair(const Particles& p, const Box& box, double extra, Visit&& visit) {
    const std::size_t n = p.size();
    if (n < 2) return;
    const CellGrid grid(p, box, extra);
    for (std::size_t i = 0; i < n; ++i)
        grid.for_each_neighbour<true>(i, [&](std::uint32_t j, double dx, double dy) {
            visit(static_cast<std::uint32_t>(i), j, dx, dy);
        });
}

} // namespace shockdem::dem
