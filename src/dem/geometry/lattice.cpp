#include "dem/geometry/lattice.hpp"

#include "core/error.hpp"
#include "dem/cell_list.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace shockdem::dem {
namespace {

constexpr double sqrt3 = 1.7320508075688772;
constexpr double pi = 3.14159265358979323846;

double reduce_angle(double deg) {
    double a = std::fmod(deg, 60.0);
    if (a < 0) a += 60.0;
    return a;
}
bool near(double a, double b) { return std::abs(a - b) < 1e-9; }

// Number of lattice lines of spacing `pitch` fitting in `extent` (a tolerance so that 27 um / 9 um = 3 exactly).
std::size_t fit(double extent, double pitch) {
    return static_cast<std::size_t>(std::floor(extent / pitch * (1.0 + 1e-12) + 1e-9));
}

} // namespace

LatticeCounts lattice_counts(double length, double height, double d, double angle_deg) {
    const double a = reduce_angle(angle_deg);
    if (near(a, 30.0)) return {fit(length, d * 0.5 * sqrt3), fit(height, d)};
    if (near(a, 0.0)) return {fit(length, d), fit(height, d * 0.5 * sqrt3)};
    return {0, 0};
}

Configuration empty_configuration(double y_lo, double y_hi, bool periodic_y, double diameter, double thickness,
                                  double density) {
    if (!(diameter > 0) || !(thickness > 0) || !(density > 0))
        throw InputError("lattice: diameter, thickness and density must be positive");
    if (periodic_y && !(y_hi > y_lo)) throw InputError("lattice: the periodic y range must have y_hi > y_lo");
    Configuration c;
    c.box.y_lo = y_lo;
    c.box.y_hi = y_hi;
    c.box.periodic_y = periodic_y;
    c.diameter = diameter;
    c.thickness = thickness;
    c.density = density;
    return c;
}

std::size_t add_lattice_rectangle(Configuration& c, const LatticeRectangle& r) {
    const double d = r.diameter;
    if (!(d > 0) || !(r.length > 0) || !(r.height > 0))
        throw InputError("lattice rectangle: diameter, length and height must be positive");
    const double a = reduce_angle(r.angle_deg);
    const double cell_area = 0.5 * sqrt3 * d * d;
    const double mass = c.density * cell_area * c.thickness;
    auto& p = c.particles;
    const std::size_t before = p.size();
    auto add = [&](double x, double y) {
        p.add(x, c.box.wrap_y(y), r.vx, r.vy, mass, cell_area, 0.5 * d, r.body, r.grain,
              static_cast<std::int64_t>(p.size()), r.temperature_K);
    };
    const bool spans_period = c.box.periodic_y && near(r.height, c.box.Ly()) && near(r.y0, c.box.y_lo);
    // Reserve: the rectangle holds about area / cell area sites (+ a margin row and column).
    const double estimate = (r.length / d + 2.0) * (r.height / (0.5 * sqrt3 * d) + 2.0);
    p.reserve(before + static_cast<std::size_t>(estimate));
    if (near(a, 30.0)) {
        const double dxc = 0.5 * sqrt3 * d;
        const std::size_t ncol = fit(r.length, dxc), nrow = fit(r.height, d);
        if (spans_period && std::abs(static_cast<double>(nrow) * d - r.height) > 1e-9 * r.height)
            throw InputError(fmt::format("lattice: a 30 deg lattice tiles a y period only if it is a multiple of d "
                                         "({} m is {} d)", r.height, r.height / d));
        for (std::size_t k = 0; k < ncol; ++k) {
            const double shift = ((k + static_cast<std::size_t>(r.column_parity)) % 2) ? 0.5 : 0.0;
            for (std::size_t l = 0; l < nrow; ++l)
                add(r.x0 + (static_cast<double>(k) + 0.5) * dxc, r.y0 + (static_cast<double>(l) + 0.25 + shift) * d);
        }
    } else if (near(a, 0.0)) {
        const double dyr = 0.5 * sqrt3 * d;
        const std::size_t nrow = fit(r.height, dyr);
        if (spans_period && (std::abs(static_cast<double>(nrow) * dyr - r.height) > 1e-9 * r.height || nrow % 2))
            throw InputError(fmt::format("lattice: a 0 deg lattice tiles a y period only if it is a multiple of "
                                         "sqrt3 d ({} m is {} sqrt3 d)", r.height, r.height / (sqrt3 * d)));
        for (std::size_t l = 0; l < nrow; ++l) {
            const double shift = (l % 2) ? 0.5 : 0.0;
            for (std::size_t k = 0;; ++k) {
                const double x = (static_cast<double>(k) + 0.5 + shift) * d;
                if (x > r.length * (1.0 + 1e-12)) break;
                add(r.x0 + x, r.y0 + (static_cast<double>(l) + 0.5) * dyr);
            }
        }
    } else {
        if (spans_period)
            throw InputError(fmt::format("lattice: angle {} deg cannot tile a periodic y range (use 0 or 30 modulo 60)",
                                         r.angle_deg));
        const double th = r.angle_deg * pi / 180.0;
        const double a1x = d * std::cos(th), a1y = d * std::sin(th);
        const double a2x = d * std::cos(th + pi / 3), a2y = d * std::sin(th + pi / 3);
        const double cx = r.x0 + 0.5 * r.length, cy = r.y0 + 0.5 * r.height;
        const long nmax = static_cast<long>(std::ceil(std::hypot(r.length, r.height) / d * 1.2)) + 2;
        for (long n2 = -nmax; n2 <= nmax; ++n2)
            for (long n1 = -nmax; n1 <= nmax; ++n1) {
                const double x = cx + static_cast<double>(n1) * a1x + static_cast<double>(n2) * a2x;
                const double y = cy + static_cast<double>(n1) * a1y + static_cast<double>(n2) * a2y;
                if (x >= r.x0 && x < r.x0 + r.length && y >= r.y0 && y < r.y0 + r.height) add(x, y);
            }
    }
    return p.size() - before;
}

void form_bonds(Configuration& c, double tolerance, bool across_bodies) {
    struct B { std::uint32_t i, j; double dx, dy; };
    std::vector<B> list;
    const auto& p = c.particles;
    list.reserve(3 * p.size() + 16);  // a triangular lattice has 3 bonds per site
    double rmax = 0.0;
    for (double r : p.radius) rmax = std::max(rmax, r);
    if (c.box.periodic_y && c.box.Ly() < 4.0 * rmax * (1.0 + tolerance))
        throw InputError(fmt::format("lattice: the y period {} m is shorter than two diameters ({} m): a pair would be "
                                     "neighbours through two periodic images",
                                     c.box.Ly(), 4.0 * rmax));
    for_each_close_pair(p, c.box, 2.0 * rmax * tolerance, [&](std::uint32_t i, std::uint32_t j, double dx, double dy) {
        if (p.body[i] != p.body[j] && !across_bodies) return;
        const double rc = (p.radius[i] + p.radius[j]) * (1.0 + tolerance);
        if (dx * dx + dy * dy < rc * rc) list.push_back({i, j, dx, dy});
    });
    // The search visits i in ascending order, so the list is sorted by i already: sorting each i's few partners by
    // j gives the (i, j) order (the pairs are distinct) without sorting the whole list.
    for (std::size_t a = 0; a < list.size();) {
        std::size_t b = a + 1;
        while (b < list.size() && list[b].i == list[a].i) ++b;
        std::sort(list.begin() + static_cast<std::ptrdiff_t>(a), list.begin() + static_cast<std::ptrdiff_t>(b),
                  [](const B& u, const B& v) { return u.j < v.j; });
        a = b;
    }
    c.bonds.clear();
    c.bonds.i.reserve(list.size());
    c.bonds.j.reserve(list.size());
    c.bonds.damping.reserve(list.size());
    c.bonds.ref_dx.reserve(list.size());
    c.bonds.ref_dy.reserve(list.size());
    for (const B& b : list) {
        c.bonds.i.push_back(b.i);
        c.bonds.j.push_back(b.j);
        c.bonds.damping.push_back(0.0);
        c.bonds.ref_dx.push_back(b.dx);
        c.bonds.ref_dy.push_back(b.dy);
    }
}

Configuration build_flyer_plate(const FlyerPlateParams& q) {
    if (!(q.density > 0)) throw InputError("flyer plate: density must be positive");
    if (!(q.flyer_length > 0) || !(q.target_length > 0) || !(q.width > 0) || !(q.diameter > 0))
        throw InputError("flyer plate: lengths, width and diameter must be positive");
    if (!std::isfinite(q.impact_speed)) throw InputError("flyer plate: impact speed must be finite");
    const double a = reduce_angle(q.angle_deg);
    if (!near(a, 30.0) && !near(a, 0.0))
        throw InputError(fmt::format("flyer plate: lattice angle {} deg must be 0 or 30 (mod 60) to tile the y period",
                                     q.angle_deg));
    const double h = q.thickness > 0 ? q.thickness : q.diameter;
    Configuration c = empty_configuration(0.0, q.width, true, q.diameter, h, q.density);
    LatticeRectangle fl;
    fl.length = q.flyer_length;
    fl.height = q.width;
    fl.diameter = q.diameter;
    fl.angle_deg = q.angle_deg;
    fl.body = 0;
    fl.grain = 0;
    fl.vx = q.impact_speed;
    fl.temperature_K = q.temperature_K;
    add_lattice_rectangle(c, fl);
    LatticeRectangle tg = fl;
    tg.body = 1;
    tg.grain = 1;
    tg.vx = 0.0;
    tg.length = q.target_length;
    // Continue the flyer's lattice: the target starts one lattice pitch after the flyer's last column/site.
    if (near(a, 30.0)) {
        const double dxc = 0.5 * sqrt3 * q.diameter;
        const std::size_t ncol = lattice_counts(q.flyer_length, q.width, q.diameter, 30.0).columns;
        tg.x0 = static_cast<double>(ncol) * dxc;
        tg.column_parity = static_cast<int>(ncol % 2);
    } else {
        // rows with shift 1/2 hold sites up to x0 + length: the target's first site then sits d after the
        // flyer's last one in every row.
        double last_even = 0.0, last_odd = 0.0;
        for (std::size_t k = 0; (static_cast<double>(k) + 0.5) * q.diameter <= q.flyer_length * (1 + 1e-12); ++k)
            last_even = (static_cast<double>(k) + 0.5) * q.diameter;
        for (std::size_t k = 0; (static_cast<double>(k) + 1.0) * q.diameter <= q.flyer_length * (1 + 1e-12); ++k)
            last_odd = (static_cast<double>(k) + 1.0) * q.diameter;
        if (!near(last_odd - last_even, 0.5 * q.diameter))
            throw InputError("flyer plate: at angle 0 the flyer length must be n d + f d with 0 <= f < 1/2 so that every row ends within half a diameter of the same place");
        tg.x0 = last_even + 0.5 * q.diameter;
    }
    add_lattice_rectangle(c, tg);
    form_bonds(c, 1e-6, q.bonded_interface);
    return c;
}

Configuration build_wall_impact(const WallImpactParams& q) {
    if (!(q.density > 0)) throw InputError("wall impact: density must be positive");
    if (!(q.length > 0) || !(q.width > 0) || !(q.diameter > 0))
        throw InputError("wall impact: length, width and diameter must be positive");
    const double h = q.thickness > 0 ? q.thickness : q.diameter;
    Configuration c = empty_configuration(0.0, q.width, true, q.diameter, h, q.density);
    const double gap = q.wall_gap > 0 ? q.wall_gap : 0.5 * q.diameter;
    LatticeRectangle r;
    r.length = q.length;
    r.height = q.width;
    r.diameter = q.diameter;
    r.angle_deg = q.angle_deg;
    r.vx = -q.impact_speed;
    r.temperature_K = q.temperature_K;
    // The first column/site sits half a pitch inside x0; shift so it is `gap` from the wall at x = 0.
    const double a = reduce_angle(q.angle_deg);
    const double half_pitch = near(a, 30.0) ? 0.25 * sqrt3 * q.diameter : 0.5 * q.diameter;
    r.x0 = gap - half_pitch;
    add_lattice_rectangle(c, r);
    form_bonds(c);
    return c;
}

} // namespace shockdem::dem
