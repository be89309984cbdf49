#include "dem/geometry/power_cells.hpp"

#include "core/error.hpp"
#include "dem/cell_list.hpp"

#include <fmt/format.h>

#include <cmath>

namespace shockdem::dem {
namespace {

struct Pt { double x, y; };

// Keeps the part of the convex polygon `poly` with a x + b y <= c (Sutherland-Hodgman, one edge).
void clip(std::vector<Pt>& poly, double a, double b, double c, std::vector<Pt>& scratch) {
    scratch.clear();
    const std::size_t n = poly.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Pt P = poly[k], Q = poly[(k + 1) % n];
        const double fp = a * P.x + b * P.y - c, fq = a * Q.x + b * Q.y - c;
        if (fp <= 0) scratch.push_back(P);
        if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
            const double t = fp / (fp - fq);
            scratch.push_back({P.x + t * (Q.x - P.x), P.y + t * (Q.y - P.y)});
        }
    }
    poly.swap(scratch);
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
    // Neighbour lists within 2 reach (both directions), relative positions by minimum image.
    std::vector<std::vector<std::uint32_t>> nb(n);
    std::vector<std::vector<Pt>> rel(n);
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    for_each_close_pair(p, box, std::max(0.0, 2.0 * reach - 2.0 * rmax), [&](std::uint32_t i, std::uint32_t j, double dx, double dy) {
        nb[i].push_back(j);
        rel[i].push_back({dx, dy});
        nb[j].push_back(i);
        rel[j].push_back({-dx, -dy});
    });
    std::vector<double> out(n, 0.0);
    std::vector<Pt> poly, scratch;
    for (std::size_t i = 0; i < n; ++i) {
        // Coordinates relative to element i.
        const double lo = std::max(-reach, x_lo - p.x[i]), hi = std::min(reach, x_hi - p.x[i]);
        poly = {{lo, -reach}, {hi, -reach}, {hi, reach}, {lo, reach}};
        const double ri2 = p.radius[i] * p.radius[i];
        for (std::size_t k = 0; k < nb[i].size(); ++k) {
            const Pt D = rel[i][k];
            const double rj = p.radius[nb[i][k]];
            // |q|^2 - ri^2 <= |q - D|^2 - rj^2  <=>  2 q.D <= |D|^2 + ri^2 - rj^2
            clip(poly, 2.0 * D.x, 2.0 * D.y, D.x * D.x + D.y * D.y + ri2 - rj * rj, scratch);
            if (poly.empty()) break;
        }
        for (const Pt& q : poly)
            if (std::abs(q.y) >= reach * (1 - 1e-12) || (std::abs(q.x) >= reach * (1 - 1e-12)))
                throw SolverError(fmt::format("power cells: the cell of element {} reaches its search square ({} m); "
                                              "a hole larger than the search reach",
                                              i, reach));
        out[i] = area(poly);
    }
    (void)box;
    return out;
}

} // namespace shockdem::dem
