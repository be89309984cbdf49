#pragma once
// Cell-list pair search: every pair i < j closer than r_i + r_j + extra (minimum image in a periodic y), in
// O(N); CellGrid answers the same question per element (all neighbours of i), so a search can run in parallel. Cells are at least as large as the largest cutoff; with fewer than three cells across the y period
// every y cell is visited once (so no pair is found twice through two images).
#include "core/error.hpp"
#include "core/heap_bytes.hpp"
#include "dem/box.hpp"
#include "dem/particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <limits>
#include <vector>

namespace shockdem::dem {

// Where the grid's cells lie, given from outside: a decomposed simulation (domain.hpp) cuts every process's grid like
// the whole model's (the smallest x and y and the largest radius of all its elements), so that a cell holds the same
// elements, less those beyond the ghost layer, and a search visits an element's neighbours in the same order.
struct GridFrame {
    bool set = false;  // false: the frame of the particles given (one process)
    double x_min = 0.0, y_min = 0.0, y_max = 0.0, r_max = 0.0;
};

// The grid itself: built once (serially, O(N)), then queried per element, from any number of threads.
class CellGrid {
public:
    CellGrid() = default;
    CellGrid(const Particles& p, const Box& box, double extra) { build(p, box, extra); }

    // (Re)builds the grid for these positions, reusing this grid's storage: a search repeated every few dozen
    // steps allocates (and the kernel zeroes) nothing once the sizes have settled.
    void build(const Particles& p, const Box& box, double extra, const GridFrame& frame = {}) {
        p_ = &p;
        box_ = &box;
        extra_ = extra;
        frame_ = frame;
        fill_cells();
    }

    // visit(j, dx, dy) for every j != i (UpperOnly: every j > i) closer than r_i + r_j + extra, dx, dy = x_j - x_i
    // (minimum image), in a fixed order (cells x-major, then y, each cell in index order). Read-only: safe to call
    // concurrently.
    template <bool UpperOnly = false, class Visit>
    void for_each_neighbour(std::size_t i, Visit&& visit) const {
        // No divisions here (tens of cycles each, five per element): the cell's column and row are stored, and a
        // row off the grid wraps by one period.
        const long cx = cell_x_[i], cy = cell_y_[i];
        long ys[3];
        int nys = 0;
        const bool all_y = per_ && ncy_ < 3;
        if (!all_y) {
            for (long d = -1; d <= 1; ++d) {
                long k = cy + d;
                if (per_) k = k < 0 ? k + ncy_ : (k >= ncy_ ? k - ncy_ : k);
                else if (k < 0 || k >= ncy_) continue;
                ys[nys++] = k;
            }
        }
        // Locals, not members: visit() may store through pointers the compiler cannot tell from this grid's
        // data, which would reload every member in the innermost loop.
        const double* x = x_.data();  // in cell order: a cell's elements are read contiguously
        const double* y = y_.data();
        const double* r = r_.data();
        const std::uint32_t* start = start_.data();
        const std::uint32_t* order = order_.data();
        const bool periodic = box_->periodic_y;
        const double L = box_->Ly(), half_L = 0.5 * L;  // Box::min_image_dy's, once per element
        const double extra = extra_;
        const long ncx = ncx_, ncy = ncy_;
        const double xi = p_->x[i], yi = p_->y[i], ri = p_->radius[i];
        // The distance test writes every candidate to a small buffer and advances its end by the test's outcome, so
        // the loop has no branch on it (about half the candidates are in range, an unpredictable branch that cost
        // more than the arithmetic); visit() then runs on the buffer in the same order.
        constexpr std::uint32_t kBuf = 64;
        std::uint32_t jb[kBuf];
        double dxb[kBuf], dyb[kBuf];
        std::uint32_t nb = 0;
        const auto flush = [&] {
            for (std::uint32_t k = 0; k < nb; ++k) visit(jb[k], dxb[k], dyb[k]);
            nb = 0;
        };
        for (long ex = std::max(0L, cx - 1); ex <= std::min(ncx - 1, cx + 1); ++ex) {
            const long ny = all_y ? ncy : nys;
            for (long q = 0; q < ny; ++q) {
                const long ey = all_y ? q : ys[q];
                const std::size_t c = static_cast<std::size_t>(ex * ncy + ey);
                std::uint32_t s = start[c];
                const std::uint32_t end = start[c + 1];
                if constexpr (UpperOnly) {
                    // A cell lists its elements in index order: those not above i are a leading run (often the
                    // whole cell, or none of it), skipped without a distance each.
                    if (s == end || order[end - 1] <= i) continue;
                    while (order[s] <= i) ++s;
                }
                for (; s < end; ++s) {
                    const std::uint32_t j = order[s];
                    const double dx = x[s] - xi;
                    double dy = y[s] - yi;
                    if (periodic) {  // Box::min_image_dy
                        dy = dy > half_L ? dy - L : dy;
                        dy = dy < -half_L ? dy + L : dy;
                    }
                    const double rc = ri + r[s] + extra;
                    jb[nb] = j;
                    dxb[nb] = dx;
                    dyb[nb] = dy;
                    const bool in = dx * dx + dy * dy < rc * rc;
                    nb += (UpperOnly ? in : (in & (j != i))) ? 1u : 0u;
                    if (nb == kBuf) flush();
                }
            }
        }
        flush();
    }

    std::size_t memory_bytes() const { return heap_bytes(cell_of_, cell_x_, cell_y_, start_, order_, fill_, x_, y_, r_); }

private:
    void fill_cells() {
        const Particles& p = *p_;
        const Box& box = *box_;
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
        // With a frame: the whole model's columns from its smallest x, this grid holding those of its own elements
        // (first_col_ the first; each element's column computed as the whole model's grid computes it).
        const double local_xmin = xmin;
        if (frame_.set) {
            xmin = frame_.x_min;
            ymin = frame_.y_min;
            ymax = frame_.y_max;
            rmax = frame_.r_max;
        }
        const double cut = 2.0 * rmax + extra_;
        // A diverged state (NaN, or elements flung across kilometres within one step) would make the cell grid
        // below undefined or exhaust memory before the run's watchdog sees it: stop here, as the run's failure.
        const double cells_x = (xmax - local_xmin) / cut, cells_y = (ymax - ymin) / cut;
        if (!std::isfinite(cells_x) || !std::isfinite(cells_y) || !(cut > 0.0) ||
            cells_x * std::max(1.0, box.periodic_y ? 1.0 : cells_y) > 16.0 * static_cast<double>(n) + 1.0e6)
            throw SolverError(fmt::format("contact search: the elements spread over x in [{:g}, {:g}] m, y in [{:g}, {:g}] m "
                                          "({} elements): the run diverged",
                                          xmin, xmax, ymin, ymax, n));
        const double csx = cut;
        const long first_col = frame_.set ? std::max(0L, static_cast<long>((local_xmin - xmin) / csx)) : 0L;
        ncx_ = frame_.set ? std::max(1L, static_cast<long>((xmax - xmin) / csx) - first_col + 1)
                          : std::max(1L, static_cast<long>(std::floor(cells_x)) + 1);
        per_ = box.periodic_y;
        const double y0 = per_ ? box.y_lo : ymin;
        const double Ly = per_ ? box.Ly() : (ymax - ymin);
        ncy_ = per_ ? std::max(1L, static_cast<long>(std::floor(Ly / cut)))
                    : std::max(1L, static_cast<long>(std::floor(Ly / cut)) + 1);
        const double csy = per_ ? Ly / static_cast<double>(ncy_) : cut;
        cell_of_.resize(n);
        cell_x_.resize(n);
        cell_y_.resize(n);
        start_.assign(static_cast<std::size_t>(ncx_ * ncy_) + 1, 0);
        order_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const long cx = std::clamp(static_cast<long>((p.x[i] - xmin) / csx) - first_col, 0L, ncx_ - 1);
            const long cy = std::clamp(static_cast<long>((p.y[i] - y0) / csy), 0L, ncy_ - 1);
            cell_of_[i] = static_cast<std::uint32_t>(cx * ncy_ + cy);
            cell_x_[i] = static_cast<std::uint32_t>(cx);
            cell_y_[i] = static_cast<std::uint32_t>(cy);
            ++start_[cell_of_[i] + 1];
        }
        for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
        fill_.assign(start_.begin(), start_.end() - 1);
        for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
        x_.resize(n);
        y_.resize(n);
        r_.resize(n);
        for (std::size_t s = 0; s < n; ++s) {
            x_[s] = p.x[order_[s]];
            y_[s] = p.y[order_[s]];
            r_[s] = p.radius[order_[s]];
        }
    }

    const Particles* p_ = nullptr;
    const Box* box_ = nullptr;
    double extra_ = 0.0;
    GridFrame frame_;
    long ncx_ = 1, ncy_ = 1;
    bool per_ = false;
    std::vector<std::uint32_t> cell_of_, cell_x_, cell_y_, start_, order_;  // cell_of_ = cell_x_ * ncy_ + cell_y_
    std::vector<std::uint32_t> fill_;  // build scratch
    std::vector<double> x_, y_, r_;  // positions and radii in cell order (order_)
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
