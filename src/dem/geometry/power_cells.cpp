#include "dem/geometry/power_cells.hpp"

#include "core/error.hpp"
#include "dem/cell_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace shockdem::dem {
namespace {

struct Pt { double x, y; };

// Largest |q|^2 over the vertices.
double max_norm2(const std::vector<Pt>& poly) {
    double m = 0.0;
    for (const Pt& q : poly) {
        const double r2 = q.x * q.x + q.y * q.y;
        m = r2 > m ? r2 : m;
    }
    return m;
}

// Keeps the part of the convex polygon `poly` with a x + b y <= c (Sutherland-Hodgman, one edge). A polygon with
// no vertex outside is left as it is (the pass would copy every vertex and add none). Returns the largest |q|^2
// of the new vertices, or -1 where nothing changed.
double clip(std::vector<Pt>& poly, double a, double b, double c, std::vector<Pt>& scratch, std::vector<double>& f) {
    const std::size_t n = poly.size();
    f.resize(n);
    bool outside = false;
    for (std::size_t k = 0; k < n; ++k) {
        f[k] = a * poly[k].x + b * poly[k].y - c;
        outside = outside || f[k] > 0;
    }
    if (!outside) return -1.0;
    scratch.clear();
    double extent2 = 0.0;
    auto keep = [&](Pt q) {
        scratch.push_back(q);
        const double r2 = q.x * q.x + q.y * q.y;
        extent2 = r2 > extent2 ? r2 : extent2;
    };
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t l = k + 1 == n ? 0 : k + 1;
        const Pt P = poly[k], Q = poly[l];
        const double fp = f[k], fq = f[l];
        if (fp <= 0) keep(P);
        if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
            const double t = fp / (fp - fq);
            keep({P.x + t * (Q.x - P.x), P.y + t * (Q.y - P.y)});
        }
    }
    poly.swap(scratch);
    return extent2;
}

double area(const std::vector<Pt>& poly) {
    double s = 0.0;
    for (std::size_t k = 0; k < poly.size(); ++k) {
        const Pt P = poly[k], Q = poly[(k + 1) % poly.size()];
        s += P.x * Q.y - Q.x * P.y;
    }
    return 0.5 * std::abs(s);
}

} // namespace

std::vector<double> power_cell_areas(const Particles& p, const Box& box, double x_lo, double x_hi, double reach) {
    const std::size_t n = p.size();
    std::vector<double> out(n, 0.0);
    if (n == 0) return out;
    // Neighbours within 2 reach, relative positions by minimum image. Each cell is clipped by its neighbours in a
    // fixed order, which the clipped vertices' bits depend on: first those of lower index (ascending), then those
    // of higher index in the cell grid's visiting order (the order of a pair search over i < j).
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    const CellGrid grid(p, box, std::max(0.0, 2.0 * reach - 2.0 * rmax));
    struct Near { std::uint32_t j; Pt d; };
    std::vector<Near> lower, upper;
    std::vector<Pt> poly, scratch;
    std::vector<double> side;  // clip scratch
    for (std::size_t i = 0; i < n; ++i) {
        lower.clear();
        upper.clear();
        grid.for_each_neighbour(i, [&](std::uint32_t j, double dx, double dy) {
            (j < i ? lower : upper).push_back({j, {dx, dy}});
        });
        std::sort(lower.begin(), lower.end(), [](const Near& a, const Near& b) { return a.j < b.j; });
        // Coordinates relative to element i.
        const double lo = std::max(-reach, x_lo - p.x[i]), hi = std::min(reach, x_hi - p.x[i]);
        poly = {{lo, -reach}, {hi, -reach}, {hi, reach}, {lo, reach}};
        double extent2 = max_norm2(poly);
        const double ri2 = p.radius[i] * p.radius[i];
        auto cut = [&](const Near& nb) {
            const Pt D = nb.d;
            const double rj = p.radius[nb.j];
            // |q|^2 - ri^2 <= |q - D|^2 - rj^2  <=>  2 q.D <= |D|^2 + ri^2 - rj^2
            const double a = 2.0 * D.x, b = 2.0 * D.y, c = D.x * D.x + D.y * D.y + ri2 - rj * rj;
            // A bisector beyond every vertex (|a x + b y| <= |(a, b)| max|q| < c, margin 1e-9 for the rounding of
            // the test and of clip's own sign tests) leaves the polygon as it is: skip it.
            if (c > 0.0 && (a * a + b * b) * extent2 < c * c * (1.0 - 1e-9)) return true;
            const double changed = clip(poly, a, b, c, scratch, side);
            if (changed >= 0.0) extent2 = changed;
            return !poly.empty();
        };
        bool open = true;
        for (std::size_t k = 0; open && k < lower.size(); ++k) open = cut(lower[k]);
        for (std::size_t k = 0; open && k < upper.size(); ++k) open = cut(upper[k]);
        for (const Pt& q : poly)
            if (std::abs(q.y) >= reach * (1 - 1e-12) || (std::abs(q.x) >= reach * (1 - 1e-12)))
                throw SolverError(fmt::format("power cells: the cell of element {} reaches its search square ({} m); "
                                              "a hole larger than the search reach",
                                              i, reach));
        out[i] = area(poly);
    }
    return out;
}

} // namespace shockdem::dem
