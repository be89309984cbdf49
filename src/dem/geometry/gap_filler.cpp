#include "dem/geometry/gap_filler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <queue>

namespace shockdem::dem {
namespace {

// Pruning without changing a bit. Every search below takes the minimum (clearance) or maximum (largest hole) of
// the same doubles as a loop over everything would; it only leaves out terms that a bound shows cannot win, with
// a relative margin (1e-12 on squared distances, 1e-9 where whole grid points are left out) far above the few
// ulp by which the bound and hypot can round apart.

// False where |q - c| - r >= c_now is certain from d2 = |q - c|^2 (|q - c| >= c_now + r): that disc cannot lower
// the running clearance c_now, and its hypot is not needed.
bool may_lower(double d2, double c_now, double r) {
    const double s = c_now + r;
    return s > 0.0 && d2 < s * s * (1.0 + 1e-12);
}

// min(c, |u| - r) for a disc of radius r at separation u = (ux, uy): the hypot only where may_lower.
double lower_clearance(double c, double ux, double uy, double r) {
    return may_lower(ux * ux + uy * uy, c, r) ? std::min(c, std::hypot(ux, uy) - r) : c;
}

// y separation a - b by minimum image over the period W.
double periodic_dy(double a, double b, double W) {
    double v = a - b;
    if (v > 0.5 * W) v -= W;
    else if (v < -0.5 * W) v += W;
    return v;
}

// Discs bucketed on a grid of square cells (side >= 2 r_max + cap), periodic in y, for clearance queries. Each
// cell lists its discs in the order they were added (a linked list through the discs: no vector per cell).
class DiscGrid {
public:
    DiscGrid(double length, double width, double cell) : L_(length), W_(width) {
        nx_ = std::max<long>(1, static_cast<long>(std::floor(length / cell)));
        ny_ = std::max<long>(1, static_cast<long>(std::floor(width / cell)));
        cx_ = length / static_cast<double>(nx_);
        cy_ = width / static_cast<double>(ny_);
        head_.assign(static_cast<std::size_t>(nx_ * ny_), kNone);
        tail_.assign(static_cast<std::size_t>(nx_ * ny_), kNone);
    }
    void reserve(std::size_t n) {
        discs_.reserve(n);
        next_.reserve(n);
    }
    void add(const Disc& d) {
        const auto j = static_cast<std::uint32_t>(discs_.size());
        discs_.push_back(d);
        next_.push_back(kNone);
        rmax_ = std::max(rmax_, d.r);
        const auto cell = static_cast<std::size_t>(cell_x(d.x) * ny_ + cell_y(d.y));
        if (tail_[cell] == kNone) head_[cell] = j;
        else next_[tail_[cell]] = j;
        tail_[cell] = j;
    }
    double dy(double a, double b) const { return periodic_dy(a, b, W_); }
    // f(j) for every disc of the 3 x 3 cells around q (cells x-major, then y, each in the order added): all the
    // discs closer to q than near_reach().
    template <class F>
    void for_each_near(double x, double y, F&& f) const {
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
                for (std::uint32_t j = head_[static_cast<std::size_t>(ex * ny_ + ys[k])]; j != kNone; j = next_[j]) f(j);
    }
    double near_reach() const { return std::min(cx_, cy_); }
    double largest_radius() const { return rmax_; }
    // Clearance at q, capped at `cap`; visit(id, value) sees every constraint examined (id: index into the
    // discs, or -1 / -2 for the left / right end).
    template <class Visit>
    double clearance(double x, double y, double cap, Visit&& visit) const {
        double c = std::min({cap, x, L_ - x});
        visit(-1, x);
        visit(-2, L_ - x);
        for_each_near(x, y, [&](std::uint32_t j) {
            const Disc& d = discs_[j];
            const double g = std::hypot(x - d.x, dy(y, d.y)) - d.r;
            visit(static_cast<long>(j), g);
            c = std::min(c, g);
        });
        return c;
    }
    // The same value without visits: a disc is skipped where its squared distance shows it cannot lower the
    // running minimum (may_lower), so hypot runs only for the few discs that can; the minimum is taken over the
    // same doubles as the loop above, hence the same bits. (Discs beyond the 3 x 3 cells have |q - c| - r > cap:
    // the value is the minimum over all discs.)
    double clearance(double x, double y, double cap) const {
        double c = std::min({cap, x, L_ - x});
        for_each_near(x, y, [&](std::uint32_t j) {
            const Disc& d = discs_[j];
            c = lower_clearance(c, x - d.x, dy(y, d.y), d.r);
        });
        return c;
    }
    // The same value with a hypot for every disc of the 3 x 3 cells (fill_gaps_exhaustive's reference).
    double clearance_all(double x, double y, double cap) const { return clearance(x, y, cap, [](long, double) {}); }
    const Disc& disc(std::size_t j) const { return discs_[j]; }
    double length() const { return L_; }
    double width() const { return W_; }

private:
    static constexpr std::uint32_t kNone = 0xffffffffu;
    long cell_x(double x) const { return std::clamp(static_cast<long>(x / cx_), 0L, nx_ - 1); }
    long cell_y(double y) const {
        double w = std::fmod(y, W_);
        if (w < 0) w += W_;
        return std::clamp(static_cast<long>(w / cy_), 0L, ny_ - 1);
    }
    double L_, W_, cx_ = 0, cy_ = 0, rmax_ = 0;
    long nx_ = 1, ny_ = 1;
    std::vector<std::uint32_t> head_, tail_;  // per cell: first and last disc added (kNone: empty)
    std::vector<std::uint32_t> next_;         // per disc: the next one of its cell
    std::vector<Disc> discs_;
};

// The discs that bear on the clearance within `radius` of a start point q0: those closer to it than
// radius + cap + r (any other has |q - c| - r >= cap there). The compass search evaluates the clearance hundreds
// of times around one start; most evaluations only need to know that it is below the current best, which a
// squared distance shows without a hypot.
class LocalDiscs {
public:
    // False (nothing gathered) where the grid's cells cannot guarantee every such disc.
    bool gather(const DiscGrid& g, double x0, double y0, double radius, double cap) {
        g_ = &g;
        x0_ = x0;
        y0_ = y0;
        cap_ = cap;
        discs_.clear();
        key_.clear();
        valid_ = radius > 0.0 && radius + cap + g.largest_radius() < g.near_reach() * (1.0 - 1e-9);
        if (!valid_) return false;
        radius2_ = radius * radius * (1.0 - 1e-9);
        g.for_each_near(x0, y0, [&](std::uint32_t j) {
            const Disc& d = g.disc(j);
            const double ux = x0 - d.x, uy = g.dy(y0, d.y), reach = radius + cap + d.r;
            const double d2 = ux * ux + uy * uy;
            if (d2 < reach * reach * (1.0 + 1e-9)) {
                discs_.push_back(d);
                key_.push_back(std::sqrt(d2) - d.r);
            }
        });
        // Nearest surfaces first: they are the ones that show "below" at once (the order changes no value).
        order_.resize(discs_.size());
        for (std::size_t k = 0; k < order_.size(); ++k) order_[k] = static_cast<std::uint32_t>(k);
        std::sort(order_.begin(), order_.end(), [&](std::uint32_t a, std::uint32_t b) { return key_[a] < key_[b]; });
        sorted_.clear();
        for (const auto k : order_) sorted_.push_back(discs_[k]);
        discs_.swap(sorted_);
        return true;
    }
    // q within `radius` of q0 (the plain distance: the search moves continuously from q0).
    bool covers(double x, double y) const {
        const double ux = x - x0_, uy = y - y0_;
        return valid_ && ux * ux + uy * uy <= radius2_;
    }
    // DiscGrid::clearance(x, y, cap), bit for bit, where covers(x, y).
    double clearance(double x, double y) const {
        double c = std::min({cap_, x, g_->length() - x});
        for (const Disc& d : discs_) c = lower_clearance(c, x - d.x, g_->dy(y, d.y), d.r);
        return c;
    }
    // Sets the level of at_most_level() (the current best clearance).
    void set_level(double c) {
        level_ = c;
        below2_.resize(discs_.size());
        for (std::size_t k = 0; k < discs_.size(); ++k) {
            const double s = c + discs_[k].r;
            below2_[k] = s > 0.0 ? s * s * (1.0 - 1e-12) : -1.0;
        }
    }
    // True where the clearance at q (covers(q)) is certainly <= the level: an x end or cap no higher, or a disc
    // whose surface is certainly nearer (|q - c|^2 < (level + r)^2 (1 - 1e-12)).
    bool at_most_level(double x, double y) const {
        if (std::min({cap_, x, g_->length() - x}) <= level_) return true;
        for (std::size_t k = 0; k < discs_.size(); ++k) {
            const double ux = x - discs_[k].x, uy = g_->dy(y, discs_[k].y);
            if (ux * ux + uy * uy < below2_[k]) return true;
        }
        return false;
    }

private:
    const DiscGrid* g_ = nullptr;
    double x0_ = 0, y0_ = 0, cap_ = 0, radius2_ = 0, level_ = 0;
    bool valid_ = false;
    std::vector<Disc> discs_, sorted_;
    std::vector<double> key_, below2_;
    std::vector<std::uint32_t> order_;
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

// The compass search's directions, 2 pi k / 16.
struct CompassDirections {
    static constexpr int kDirs = 16;
    double cos[kDirs], sin[kDirs];
    CompassDirections() {
        for (int k = 0; k < kDirs; ++k) {
            const double a = 2.0 * M_PI * k / kDirs;
            cos[k] = std::cos(a);
            sin[k] = std::sin(a);
        }
    }
};

// Local maximum of the clearance near (x, y): compass search, then Newton on the three nearest constraints.
// `local` is scratch (reused between calls), or null for the exhaustive reference. A compass probe needs the
// clearance only where it may beat the current best: LocalDiscs shows most probes below it from squared distances.
Disc refine(const DiscGrid& g, double x, double y, double step, double cap, LocalDiscs* local) {
    static const CompassDirections dirs;
    auto clearance = [&](double px, double py) { return local ? g.clearance(px, py, cap) : g.clearance_all(px, py, cap); };
    double c = clearance(x, y);
    if (local) {
        // Probes stay within a few steps of the start; the grid's 3 x 3 cells hold every disc that can matter there.
        local->gather(g, x, y, std::min(4.0 * step, 0.999 * (g.near_reach() - cap - g.largest_radius())), cap);
        local->set_level(c);
    }
    while (step > 1e-7 * cap) {
        bool moved = false;
        for (int k = 0; k < CompassDirections::kDirs; ++k) {
            const double nx = x + step * dirs.cos[k], ny = y + step * dirs.sin[k];
            double nc;
            if (local && local->covers(nx, ny)) {
                if (local->at_most_level(nx, ny)) continue;  // nc <= c: no move
                nc = local->clearance(nx, ny);
            } else {
                nc = clearance(nx, ny);
            }
            if (nc > c) {
                x = nx;
                y = ny;
                c = nc;
                moved = true;
                if (local) local->set_level(c);
                break;
            }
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
                const double cn = clearance(px, py);
                if (cn >= r * (1.0 - 1e-9)) result = {px, py, std::min(cn, cap)};
            }
    return result;
}

double wrap(double y, double W) {
    double w = std::fmod(y, W);
    return w < 0 ? w + W : w;
}

// The search grid: points (i h, (j + 1/2) h), i = 0..nx, j = 0..ny-1, point index i ny + j.
struct SearchGrid {
    double h = 0.0;
    long nx = 0, ny = 0;
    SearchGrid(double length, double width, double spacing)
        : h(spacing), nx(static_cast<long>(std::floor(length / spacing))), ny(static_cast<long>(std::floor(width / spacing))) {}
    double x(long i) const { return static_cast<double>(i) * h; }
    double y(long j) const { return (static_cast<double>(j) + 0.5) * h; }
    // Rows j whose y lies within `reach` of y0 (one period image), widened by one row each side, clipped.
    void rows_near(double y0, double reach, long& j0, long& j1) const {
        j0 = std::max(0L, static_cast<long>(std::floor((y0 - reach) / h - 0.5)) - 1);
        j1 = std::min(ny - 1, static_cast<long>(std::ceil((y0 + reach) / h - 0.5)) + 1);
    }
};

// Calls open(i, j), column by column (i, then j ascending), for every grid point whose clearance is not certainly
// below `bound`: the others lie closer than (r_k + bound)(1 - 1e-9) to some disc k's centre, or closer than
// `bound` to an x end. A sweep over the columns with the discs that reach each one; in a column a disc covers
// one run of rows (its test is monotone in |dy| within one period image), found from the run's ends.
template <class Open>
void for_each_open_point(const std::vector<Disc>& discs, double length, double width, const SearchGrid& sg, double bound,
                         Open&& open) {
    std::vector<std::uint32_t> order;  // discs by the first x they reach
    order.reserve(discs.size());
    for (std::size_t k = 0; k < discs.size(); ++k)
        if (discs[k].r + bound > 0.0) order.push_back(static_cast<std::uint32_t>(k));
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
        return discs[a].x - (discs[a].r + bound) < discs[b].x - (discs[b].r + bound);
    });
    const std::size_t ny = static_cast<std::size_t>(sg.ny);
    std::vector<std::uint8_t> low(ny + 1, 0);
    low[ny] = 0;  // sentinel for the scan
    std::vector<std::uint32_t> active;
    std::size_t next = 0;
    const double inv_h = 1.0 / sg.h;
    for (long i = 0; i <= sg.nx; ++i) {
        const double x = sg.x(i);
        if (x < bound || length - x < bound) continue;  // clearance <= min(x, length - x) < bound
        while (next < order.size() && discs[order[next]].x - (discs[order[next]].r + bound) <= x) active.push_back(order[next++]);
        std::size_t kept = 0;
        for (const std::uint32_t k : active) {
            const Disc& d = discs[k];
            const double R = d.r + bound;
            if (d.x + R < x) continue;  // behind the sweep for good
            active[kept++] = k;
            const double ux = x - d.x, lim = R * R * (1.0 - 1e-9), rest = lim - ux * ux;
            if (!(rest > 0.0)) continue;
            auto inside = [&](long j) {
                const double uy = periodic_dy(sg.y(j), d.y, width);
                return ux * ux + uy * uy < lim;
            };
            const double half = std::sqrt(rest);
            // A window (reach + 2 h) stays within one period image of the disc.
            const bool run = R + 2.0 * sg.h < 0.25 * width;
            auto mark = [&](double yc) {
                // Rows near yc (any window will do: marking fewer points only costs time), then the run inside.
                long j0 = std::max(0L, static_cast<long>((yc - half) * inv_h - 0.5) - 1);
                long j1 = std::min(sg.ny - 1, static_cast<long>((yc + half) * inv_h + 0.5) + 1);
                if (run) {
                    while (j0 <= j1 && !inside(j0)) ++j0;
                    while (j1 >= j0 && !inside(j1)) --j1;
                    if (j0 <= j1) std::fill(low.begin() + j0, low.begin() + j1 + 1, std::uint8_t{1});
                } else {
                    for (long j = j0; j <= j1; ++j)
                        if (inside(j)) low[static_cast<std::size_t>(j)] = 1;
                }
            };
            if (d.y + half > 0.0 && d.y - half < width) mark(d.y);
            if (d.y - half < 2.0 * sg.h) mark(d.y + width);             // reaches across y = 0
            if (d.y + half > width - 2.0 * sg.h) mark(d.y - width);     // reaches across y = width
        }
        active.resize(kept);
        for (std::size_t j = 0; j < ny; ++j) {
            // Skip marked rows fast (memchr finds the next 0 byte; the sentinel stops it).
            const void* z = std::memchr(low.data() + j, 0, ny + 1 - j);
            j = static_cast<std::size_t>(static_cast<const std::uint8_t*>(z) - low.data());
            if (j >= ny) break;
            open(i, static_cast<long>(j));
        }
        std::fill(low.begin(), low.begin() + static_cast<std::ptrdiff_t>(ny), std::uint8_t{0});
    }
}

// The grid points that can still take a filler (clearance >= the threshold when the search starts), column by
// column with rows ascending, and their exact clearance, lowered as discs are placed: the same doubles as a fresh
// DiscGrid::clearance would give (a minimum over the same terms).
class LivePoints {
public:
    LivePoints(const SearchGrid& sg, double length, double width) : sg_(sg), L_(length), W_(width) {
        column_start_.assign(static_cast<std::size_t>(sg.nx) + 2, 0);
    }
    // Appends point (i, j); columns in ascending order, rows ascending within a column.
    std::uint32_t add(long i, long j, double c) {
        for (long k = last_column_ + 1; k <= i; ++k) column_start_[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(row_.size());
        last_column_ = i;
        row_.push_back(static_cast<std::int32_t>(j));
        clearance_.push_back(c);
        return static_cast<std::uint32_t>(row_.size() - 1);
    }
    void finish() {
        for (long k = last_column_ + 1; k <= sg_.nx + 1; ++k) column_start_[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(row_.size());
        last_column_ = sg_.nx + 1;
    }
    double clearance(std::uint32_t k) const { return clearance_[k]; }
    std::size_t size() const { return row_.size(); }
    // A disc was placed: every point it brings below its clearance lies within f.r + cap of it (beyond,
    // |q - f| - f.r >= cap >= the clearance).
    void lower(const Disc& f, double cap) {
        const double R = f.r + cap, h = sg_.h;
        const long i0 = std::max(0L, static_cast<long>(std::floor((f.x - R) / h)) - 1);
        const long i1 = std::min(sg_.nx, static_cast<long>(std::ceil((f.x + R) / h)) + 1);
        for (long i = i0; i <= i1; ++i) {
            const auto b = row_.begin() + column_start_[static_cast<std::size_t>(i)];
            const auto e = row_.begin() + column_start_[static_cast<std::size_t>(i) + 1];
            if (b == e) continue;
            const double ux = sg_.x(i) - f.x;
            for (const double image : {-W_, 0.0, W_}) {
                long j0, j1;
                sg_.rows_near(f.y + image, R, j0, j1);
                if (j0 > j1) continue;
                for (auto it = std::lower_bound(b, e, static_cast<std::int32_t>(j0)); it != e && *it <= j1; ++it) {
                    const std::size_t k = static_cast<std::size_t>(it - row_.begin());
                    clearance_[k] = lower_clearance(clearance_[k], ux, periodic_dy(sg_.y(*it), f.y, W_), f.r);
                }
            }
        }
    }
    double largest(double floor_value) const {
        double best = floor_value;
        for (const double c : clearance_) best = std::max(best, c);
        return best;
    }

private:
    SearchGrid sg_;
    double L_, W_;
    long last_column_ = -1;
    std::vector<std::uint32_t> column_start_;  // points of column i: [column_start_[i], column_start_[i + 1])
    std::vector<std::int32_t> row_;
    std::vector<double> clearance_;
};

// Largest clearance over the grid, at least 0, on a DiscGrid holding `discs`: a lower bound from every 4th point
// each way, then only the points not certainly below it.
double largest_on_grid(const DiscGrid& g, const std::vector<Disc>& discs, const SearchGrid& sg, double cap) {
    double best = 0.0;
    for (long i = 0; i <= sg.nx; i += 4)
        for (long j = 0; j < sg.ny; j += 4) best = std::max(best, g.clearance(sg.x(i), sg.y(j), cap));
    for_each_open_point(discs, g.length(), g.width(), sg, best,
                        [&](long i, long j) { best = std::max(best, g.clearance(sg.x(i), sg.y(j), cap)); });
    return best;
}

// fill_gaps; `exhaustive`: without any pruning (every grid point, every disc nearby, from scratch each time).
GapFillResult fill(const std::vector<Disc>& discs, double length, double width, double r_min, double r_max, bool exhaustive) {
    GapFillResult out;
    double rmax = r_max;
    for (const Disc& d : discs) rmax = std::max(rmax, d.r);
    DiscGrid g(length, width, 2.0 * rmax + r_max);
    g.reserve(discs.size() + discs.size() / 4);
    for (const Disc& d : discs) g.add(d);
    const double h = 0.5 * r_min;
    const double threshold = r_min * (1.0 - 1.0 / (2.0 * std::sqrt(2.0)));
    const SearchGrid sg(length, width, h);
    const long ny = sg.ny;
    // Candidates: clearance, -grid index (ties: lower index first), and the point's slot in `live` (not compared).
    struct Item {
        double c;
        std::int64_t neg;
        std::uint32_t slot;
        bool operator<(const Item& o) const { return c < o.c || (!(o.c < c) && neg < o.neg); }
    };
    std::priority_queue<Item> queue;
    auto point = [&](std::int64_t idx, double& x, double& y) {
        x = static_cast<double>(idx / ny) * h;
        y = (static_cast<double>(idx % ny) + 0.5) * h;
    };
    LivePoints live(sg, length, width);
    if (exhaustive) {
        for (long i = 0; i <= sg.nx; ++i)
            for (long j = 0; j < ny; ++j) {
                const double c = g.clearance_all(sg.x(i), sg.y(j), r_max);
                if (c >= threshold) queue.push({c, -(static_cast<std::int64_t>(i) * ny + j), 0});
            }
    } else {
        for_each_open_point(discs, length, width, sg, threshold, [&](long i, long j) {
            const double c = g.clearance(sg.x(i), sg.y(j), r_max);
            if (c >= threshold) queue.push({c, -(static_cast<std::int64_t>(i) * ny + j), live.add(i, j, c)});
        });
    }
    live.finish();
    out.candidates = queue.size();
    LocalDiscs local;
    while (!queue.empty()) {
        const Item top = queue.top();
        queue.pop();
        double x, y;
        point(-top.neg, x, y);
        const double c = exhaustive ? g.clearance_all(x, y, r_max) : live.clearance(top.slot);
        if (c < threshold) continue;
        if (c < top.c * (1.0 - 1e-12)) {  // stale: a disc was placed nearby since
            queue.push({c, top.neg, top.slot});
            continue;
        }
        const Disc f = refine(g, x, y, h, r_max, exhaustive ? nullptr : &local);
        if (f.r < r_min) continue;
        const Disc placed{f.x, wrap(f.y, width), f.r};
        g.add(placed);
        if (!exhaustive) live.lower(placed, r_max);
        out.fillers.push_back(placed);
    }
    if (exhaustive) {
        out.largest_remaining = 0.0;
        for (long i = 0; i <= sg.nx; ++i)
            for (long j = 0; j < ny; ++j) out.largest_remaining = std::max(out.largest_remaining, g.clearance_all(sg.x(i), sg.y(j), r_max));
        return out;
    }
    // Points never live stayed below the threshold; if no live point is above it, look at every point.
    out.largest_remaining = live.largest(0.0);
    if (out.largest_remaining < threshold) {
        std::vector<Disc> all = discs;
        all.insert(all.end(), out.fillers.begin(), out.fillers.end());
        out.largest_remaining = largest_on_grid(g, all, sg, r_max);
    }
    return out;
}

} // namespace

double largest_clearance(const std::vector<Disc>& discs, double length, double width, double spacing, double cap) {
    double rmax = 0.0;
    for (const Disc& d : discs) rmax = std::max(rmax, d.r);
    DiscGrid g(length, width, 2.0 * rmax + cap);
    for (const Disc& d : discs) g.add(d);
    return largest_on_grid(g, discs, SearchGrid(length, width, spacing), cap);
}

GapFillResult fill_gaps(const std::vector<Disc>& discs, double length, double width, double r_min, double r_max) {
    return fill(discs, length, width, r_min, r_max, false);
}

GapFillResult fill_gaps_exhaustive(const std::vector<Disc>& discs, double length, double width, double r_min, double r_max) {
    return fill(discs, length, width, r_min, r_max, true);
}

} // namespace shockdem::dem
