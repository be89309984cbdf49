#include "dem/geometry/gap_filler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>

namespace shockdem::dem {
namespace {

// Discs bucketed on a grid of square cells (side >= 2 r_max + cap), periodic in y, for clearance queries.
class DiscGrid {
public:
    DiscGrid(double length, double width, double cell) : L_(length), W_(width) {
        nx_ = std::max<long>(1, static_cast<long>(std::floor(length / cell)));
        ny_ = std::max<long>(1, static_cast<long>(std::floor(width / cell)));
        cx_ = length / static_cast<double>(nx_);
        cy_ = width / static_cast<double>(ny_);
        cells_.resize(static_cast<std::size_t>(nx_ * ny_));
    }
    void add(const Disc& d) {
        discs_.push_back(d);
        cells_[static_cast<std::size_t>(cell_x(d.x) * ny_ + cell_y(d.y))].push_back(static_cast<std::uint32_t>(discs_.size() - 1));
    }
    double dy(double a, double b) const {
        double v = a - b;
        if (v > 0.5 * W_) v -= W_;
        else if (v < -0.5 * W_) v += W_;
        return v;
    }
    // Clearance at q, capped at `cap`; visit(id, value) sees every constraint examined (id: index into the
    // discs, or -1 / -2 for the left / right end).
    template <class Visit>
    double clearance(double x, double y, double cap, Visit&& visit) const {
        double c = std::min({cap, x, L_ - x});
        visit(-1, x);
        visit(-2, L_ - x);
        const long ix = cell_x(x), iy = cell_y(y);
        long ys[3];
        int nys = 0;
        if (ny_ < 3) {
            for (long k = 0; k < ny_; ++k) ys[nys++] = k;
        } else {
            for (long k = -1; k <= 1; ++k) ys[nys++] = ((iy + k) % ny_ + ny_) % ny_;
        }
        for (long ex = std::max(0L, ix - 1); ex <= std::min(nx_ - 1, ix + 1); ++ex)
            for (int k = 0; k < nys; ++k)
                for (const std::uint32_t j : cells_[static_cast<std::size_t>(ex * ny_ + ys[k])]) {
                    const Disc& d = discs_[j];
                    const double g = std::hypot(x - d.x, dy(y, d.y)) - d.r;
                    visit(static_cast<long>(j), g);
                    c = std::min(c, g);
                }
        return c;
    }
    double clearance(double x, double y, double cap) const {
        return clearance(x, y, cap, [](long, double) {});
    }
    const Disc& disc(std::size_t j) const { return discs_[j]; }
    double length() const { return L_; }
    double width() const { return W_; }

private:
    long cell_x(double x) const { return std::clamp(static_cast<long>(x / cx_), 0L, nx_ - 1); }
    long cell_y(double y) const {
        double w = std::fmod(y, W_);
        if (w < 0) w += W_;
        return std::clamp(static_cast<long>(w / cy_), 0L, ny_ - 1);
    }
    double L_, W_, cx_ = 0, cy_ = 0;
    long nx_ = 1, ny_ = 1;
    std::vector<std::vector<std::uint32_t>> cells_;
    std::vector<Disc> discs_;
};

// A constraint g(q) = |q - c| - r (disc) or the distance to an x end, with its gradient.
double constraint_value(const DiscGrid& g, long id, double x, double y, double* gx, double* gy) {
    if (id == -1) { *gx = 1; *gy = 0; return x; }
    if (id == -2) { *gx = -1; *gy = 0; return g.length() - x; }
    const Disc& d = g.disc(static_cast<std::size_t>(id));
    const double ux = x - d.x, uy = g.dy(y, d.y), l = std::hypot(ux, uy);
    *gx = l > 0 ? ux / l : 0;
    *gy = l > 0 ? uy / l : 0;
    return l - d.r;
}

// Newton on g_k(p) = r for the three constraints `ids` (the disc tangent to all three); false if singular or
// not converged.
bool newton_tangent(const DiscGrid& g, const long ids[3], double& px, double& py, double& r, double cap) {
    for (int it = 0; it < 40; ++it) {
        double J[3][3], F[3];
        for (int k = 0; k < 3; ++k) {
            double gx, gy;
            F[k] = constraint_value(g, ids[k], px, py, &gx, &gy) - r;
            J[k][0] = gx;
            J[k][1] = gy;
            J[k][2] = -1.0;
        }
        auto det3 = [](const double M[3][3]) {
            return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                   M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
        };
        const double det = det3(J);
        if (!(std::abs(det) > 1e-12)) return false;
        double step[3];
        for (int col = 0; col < 3; ++col) {  // Cramer's rule for J step = -F
            double M[3][3];
            for (int a = 0; a < 3; ++a)
                for (int b = 0; b < 3; ++b) M[a][b] = b == col ? -F[a] : J[a][b];
            step[col] = det3(M) / det;
        }
        px += step[0];
        py += step[1];
        r += step[2];
        if (!std::isfinite(px) || !std::isfinite(py) || !std::isfinite(r)) return false;
        if (std::abs(step[0]) + std::abs(step[1]) + std::abs(step[2]) < 1e-12 * cap) return r > 0;
    }
    return false;
}

// Local maximum of the clearance near (x, y): compass search, then Newton on the three nearest constraints.
Disc refine(const DiscGrid& g, double x, double y, double step, double cap) {
    double c = g.clearance(x, y, cap);
    static constexpr int kDirs = 16;
    while (step > 1e-7 * cap) {
        bool moved = false;
        for (int k = 0; k < kDirs; ++k) {
            const double a = 2.0 * M_PI * k / kDirs;
            const double nx = x + step * std::cos(a), ny = y + step * std::sin(a);
            const double nc = g.clearance(nx, ny, cap);
            if (nc > c) { x = nx; y = ny; c = nc; moved = true; break; }
        }
        if (!moved) step *= 0.5;
    }
    if (c >= cap) return {x, y, cap};
    // The five smallest constraints at the compass optimum; Newton on each triple of them (the compass search
    // may stall on a ridge of two, so the third is not always the nearest), keeping the largest valid disc.
    constexpr int kNear = 5;
    std::array<std::pair<double, long>, kNear> best;
    best.fill({1e300, 0});
    g.clearance(x, y, cap, [&](long id, double v) {
        if (v < best[kNear - 1].first) {
            best[kNear - 1] = {v, id};
            std::sort(best.begin(), best.end());
        }
    });
    Disc result{x, y, c};
    for (int a = 0; a < kNear; ++a)
        for (int b = a + 1; b < kNear; ++b)
            for (int e = b + 1; e < kNear; ++e) {
                if (best[e].first > 1e299) continue;
                const long ids[3] = {best[a].second, best[b].second, best[e].second};
                double px = x, py = y, r = c;
                if (!newton_tangent(g, ids, px, py, r, cap)) continue;
                if (!(r > result.r) || std::hypot(px - x, g.dy(py, y)) > 2.0 * cap) continue;
                const double cn = g.clearance(px, py, cap);
                if (cn >= r * (1.0 - 1e-9)) result = {px, py, std::min(cn, cap)};
            }
    return result;
}

double wrap(double y, double W) {
    double w = std::fmod(y, W);
    return w < 0 ? w + W : w;
}

} // namespace

double largest_clearance(const std::vector<Disc>& discs, double length, double width, double spacing, double cap) {
    double rmax = 0.0;
    for (const Disc& d : discs) rmax = std::max(rmax, d.r);
    DiscGrid g(length, width, 2.0 * rmax + cap);
    for (const Disc& d : discs) g.add(d);
    double best = 0.0;
    const long nx = static_cast<long>(std::floor(length / spacing)), ny = static_cast<long>(std::floor(width / spacing));
    for (long i = 0; i <= nx; ++i)
        for (long j = 0; j < ny; ++j)
            best = std::max(best, g.clearance(static_cast<double>(i) * spacing, (static_cast<double>(j) + 0.5) * spacing, cap));
    return best;
}

GapFillResult fill_gaps(const std::vector<Disc>& discs, double length, double width, double r_min, double r_max) {
    GapFillResult out;
    double rmax = r_max;
    for (const Disc& d : discs) rmax = std::max(rmax, d.r);
    DiscGrid g(length, width, 2.0 * rmax + r_max);
    for (const Disc& d : discs) g.add(d);
    const double h = 0.5 * r_min;
    const double threshold = r_min * (1.0 - 1.0 / (2.0 * std::sqrt(2.0)));
    const long nx = static_cast<long>(std::floor(length / h)), ny = static_cast<long>(std::floor(width / h));
    using Item = std::pair<double, std::int64_t>;  // clearance, -grid index (ties: lower index first)
    std::priority_queue<Item> queue;
    auto point = [&](std::int64_t idx, double& x, double& y) {
        x = static_cast<double>(idx / ny) * h;
        y = (static_cast<double>(idx % ny) + 0.5) * h;
    };
    for (long i = 0; i <= nx; ++i)
        for (long j = 0; j < ny; ++j) {
            const std::int64_t idx = static_cast<std::int64_t>(i) * ny + j;
            double x, y;
            point(idx, x, y);
            const double c = g.clearance(x, y, r_max);
            if (c >= threshold) queue.push({c, -idx});
        }
    out.candidates = queue.size();
    while (!queue.empty()) {
        const auto [c_old, neg] = queue.top();
        queue.pop();
        double x, y;
        point(-neg, x, y);
        const double c = g.clearance(x, y, r_max);
        if (c < threshold) continue;
        if (c < c_old * (1.0 - 1e-12)) {  // stale: a disc was placed nearby since
            queue.push({c, neg});
            continue;
        }
        const Disc f = refine(g, x, y, h, r_max);
        if (f.r < r_min) continue;
        const Disc placed{f.x, wrap(f.y, width), f.r};
        g.add(placed);
        out.fillers.push_back(placed);
    }
    out.largest_remaining = 0.0;
    for (long i = 0; i <= nx; ++i)
        for (long j = 0; j < ny; ++j) {
            double x, y;
            point(static_cast<std::int64_t>(i) * ny + j, x, y);
            out.largest_remaining = std::max(out.largest_remaining, g.clearance(x, y, r_max));
        }
    return out;
}

} // namespace shockdem::dem
