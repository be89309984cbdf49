#include "dem/geometry/polycrystal.hpp"

#include "core/error.hpp"
#include "dem/cell_list.hpp"
#include "dem/geometry/gap_filler.hpp"
#include "dem/geometry/power_cells.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace shockdem::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

void validate(const PolycrystalParams& q) {
    if (!(q.density > 0)) throw InputError("polycrystal: density must be positive");
    if (!(q.length > 0) || !(q.width > 0) || !(q.diameter > 0))
        throw InputError("polycrystal: length, width and element diameter must be positive");
    if (q.grains == 0) throw InputError("polycrystal: the number of grains must be at least 1 (got 0)");
    const double size = mean_grain_size(q.length, q.width, q.grains);
    if (q.grains > 1 && size < 2.0 * q.diameter)
        throw InputError(fmt::format("polycrystal: mean grain size {:.4g} um is below two element diameters ({:.4g} um)",
                                     size * 1e6, 2e6 * q.diameter));
    if (!(q.filler_ratio > kMinFillerRatio && q.filler_ratio < 1.0))
        throw InputError(fmt::format("polycrystal: filler diameter ratio {} must lie in ({:.4f}, 1) (at or below "
                                     "{:.4f} every interstice of a perfect lattice would be filled)",
                                     q.filler_ratio, kMinFillerRatio, kMinFillerRatio));
    if (!(q.gap_tolerance > 0.0 && q.gap_tolerance < 0.1))
        throw InputError(fmt::format("polycrystal: gap tolerance {} must lie in (0, 0.1)", q.gap_tolerance));
    if (!std::isfinite(q.impact_speed)) throw InputError("polycrystal: impact speed must be finite");
}

PolycrystalModel single_crystal(const PolycrystalParams& q) {
    WallImpactParams w;
    w.length = q.length;
    w.width = q.width;
    w.diameter = q.diameter;
    w.angle_deg = q.fixed_angle_deg >= 0.0 ? q.fixed_angle_deg : 30.0;
    w.impact_speed = q.impact_speed;
    w.thickness = q.thickness;
    w.density = q.density;
    w.temperature_K = q.temperature_K;
    PolycrystalModel m;
    m.config = build_wall_impact(w);
    m.grains = random_voronoi_grains(q.length, q.width, 1, q.seed, w.angle_deg);
    const std::size_t n = m.config.particles.size();
    m.boundary.assign(n, 0);
    m.filler.assign(n, 0);
    m.boundary_distance.assign(n, std::numeric_limits<double>::infinity());
    m.lattice_elements = n;
    m.bonds = m.config.bonds.size();
    for (std::size_t i = 0; i < n; ++i) m.cell_area_sum += m.config.particles.cell_area[i];
    return m;
}

constexpr int kRepairPasses = 3;
// An element is weakly bonded if its bond directions n do not span the plane: fewer than two bonds, or the
// eigenvalue ratio of sum n n^T below 0.1 (two bonds more than ~145 deg or less than ~35 deg apart).
constexpr double kSpanRatio = 0.1;

std::vector<std::size_t> weakly_bonded(const Configuration& c) {
    const std::size_t n = c.particles.size();
    std::vector<double> bxx(n, 0.0), byy(n, 0.0), bxy(n, 0.0);
    for (std::size_t b = 0; b < c.bonds.size(); ++b) {
        const double l = std::hypot(c.bonds.ref_dx[b], c.bonds.ref_dy[b]);
        const double nx = c.bonds.ref_dx[b] / l, ny = c.bonds.ref_dy[b] / l;
        for (const auto i : {c.bonds.i[b], c.bonds.j[b]}) {
            bxx[i] += nx * nx;
            byy[i] += ny * ny;
            bxy[i] += nx * ny;
        }
    }
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < n; ++i) {
        const double tr = bxx[i] + byy[i], det = bxx[i] * byy[i] - bxy[i] * bxy[i];
        const double disc = std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
        const double lo = 0.5 * tr - disc, hi = 0.5 * tr + disc;
        if (!(hi > 0.0) || lo < kSpanRatio * hi) out.push_back(i);
    }
    return out;
}

// A lattice site kept in its grain's cell, with its distance to the cell boundary.
struct Site { double x, y; std::int32_t grain; double depth; };

// Step 3: which sites survive the overlap removal. Pairs closer than d (1 - gap_tolerance) conflict; sites are
// taken shallowest first, and one that still conflicts with a kept site is dropped.
std::vector<std::uint8_t> overlap_survivors(const std::vector<Site>& sites, const PolycrystalParams& q, double h) {
    const double d = q.diameter;
    Configuration tmp = empty_configuration(0.0, q.width, true, d, h, q.density);
    tmp.particles.reserve(sites.size());
    for (const Site& s : sites) tmp.particles.add(s.x, tmp.box.wrap_y(s.y), 0, 0, 1, 1, 0.5 * d, 0, s.grain, 0, 0);
    // Conflicting pairs as a compressed list per site (which partner comes first does not matter below).
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    const double too_close = d * (1.0 - q.gap_tolerance);
    for_each_close_pair(tmp.particles, tmp.box, 0.0, [&](std::uint32_t i, std::uint32_t j, double dx, double dy) {
        if (dx * dx + dy * dy < too_close * too_close) pairs.emplace_back(i, j);
    });
    std::vector<std::uint32_t> conflict_start(sites.size() + 1, 0), conflict(2 * pairs.size());
    for (const auto& [i, j] : pairs) {
        ++conflict_start[i + 1];
        ++conflict_start[j + 1];
    }
    for (std::size_t i = 1; i < conflict_start.size(); ++i) conflict_start[i] += conflict_start[i - 1];
    {
        std::vector<std::uint32_t> fill(conflict_start.begin(), conflict_start.end() - 1);
        for (const auto& [i, j] : pairs) {
            conflict[fill[i]++] = j;
            conflict[fill[j]++] = i;
        }
    }
    std::vector<std::size_t> order(sites.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return sites[a].depth < sites[b].depth; });
    std::vector<std::uint8_t> alive(sites.size(), 1);
    for (const std::size_t i : order)
        for (std::uint32_t k = conflict_start[i]; k < conflict_start[i + 1]; ++k)
            if (alive[conflict[k]]) {
                alive[i] = 0;
                break;
            }
    return alive;
}

// The bonds of the discs as elements (slots = ids), in `c`, reused between repair passes: form_bonds reads only
// positions, radii and bodies, so the other fields stay zero here (place_elements writes them once, at the end).
void bond_discs(Configuration& c, const PolycrystalParams& q, const std::vector<Disc>& discs) {
    auto& p = c.particles;
    p.resize(0);
    p.resize(discs.size());
    for (std::size_t i = 0; i < discs.size(); ++i) {
        p.x[i] = discs[i].x;
        p.y[i] = c.box.wrap_y(discs[i].y);
        p.radius[i] = discs[i].r;
    }
    form_bonds(c, q.gap_tolerance);
}

// The model's elements from the final discs (slots = ids), with the bonds bond_discs found for them.
void place_elements(PolycrystalModel& m, const PolycrystalParams& q, const std::vector<Disc>& discs,
                    const std::vector<std::int32_t>& grain, BondList&& bonds, double h) {
    Configuration& c = m.config;
    c = empty_configuration(0.0, q.width, true, q.diameter, h, q.density);
    c.particles.reserve(discs.size());
    for (std::size_t i = 0; i < discs.size(); ++i)
        c.particles.add(discs[i].x, c.box.wrap_y(discs[i].y), -q.impact_speed, 0.0, 0.0, 0.0, discs[i].r, 0, grain[i],
                        static_cast<std::int64_t>(i), q.temperature_K);
    c.bonds = std::move(bonds);
}

// The rest of the model, once the elements are final: flags, distances, power-cell masses, statistics.
void finish_model(PolycrystalModel& m, const PolycrystalParams& q, const GrainLocator& locate,
                  const std::vector<std::uint8_t>& filler, double h) {
    const double d = q.diameter, L = q.length, W = q.width;
    Configuration& c = m.config;
    const std::size_t n = c.particles.size();
    m.filler = filler;
    m.boundary_distance.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        double s = 0.0;
        const std::size_t k = locate.nearest(c.particles.x[i], c.particles.y[i], &s);
        m.boundary_distance[i] = locate.distance_to_boundary(c.particles.x[i], c.particles.y[i], k, s);
    }
    const std::vector<double> areas = power_cell_areas(c.particles, c.box, 0.0, L, 2.0 * d);
    m.cell_area_sum = m.disc_area = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        c.particles.cell_area[i] = areas[i];
        c.particles.mass[i] = q.density * areas[i] * h;
        m.cell_area_sum += areas[i];
        m.disc_area += kPi * c.particles.radius[i] * c.particles.radius[i];
    }
    m.box_area = L * W;
    m.bonds = c.bonds.size();
    m.boundary = m.filler;
    m.cross_boundary_bonds = 0;
    m.largest_overlap = 0.0;
    const auto& p = c.particles;
    for (std::size_t b = 0; b < c.bonds.size(); ++b) {
        const std::uint32_t i = c.bonds.i[b], j = c.bonds.j[b];
        const double l = std::hypot(c.bonds.ref_dx[b], c.bonds.ref_dy[b]);
        m.largest_overlap = std::max(m.largest_overlap, 1.0 - l / (p.radius[i] + p.radius[j]));
        if (p.grain[i] != p.grain[j] || m.filler[i] || m.filler[j]) {
            m.boundary[i] = m.boundary[j] = 1;
            if (p.grain[i] != p.grain[j]) ++m.cross_boundary_bonds;
        }
    }
}

} // namespace

double mean_grain_size(double length, double width, std::size_t count) {
    return std::sqrt(length * width / static_cast<double>(std::max<std::size_t>(count, 1)));
}

std::size_t grain_count_for_size(double length, double width, double size) {
    return std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(length * width / (size * size))));
}

PolycrystalModel build_polycrystal(const PolycrystalParams& q) {
    validate(q);
    if (q.grains == 1) return single_crystal(q);
    const double d = q.diameter, r = 0.5 * d, L = q.length, W = q.width;
    const double h = q.thickness > 0 ? q.thickness : d;
    PolycrystalModel m;
    m.grains = random_voronoi_grains(L, W, q.grains, q.seed, q.fixed_angle_deg);
    const VoronoiGrains& G = m.grains;
    const GrainLocator locate(G);
    const std::size_t ng = G.size();

    // Reach of each cell from its seed, from a raster of spacing d/2 (+ 2 d margin for the raster's error).
    std::vector<double> reach(ng, 0.0);
    for (double x = 0.0; x <= L; x += 0.5 * d)
        for (double y = 0.0; y < W; y += 0.5 * d) {
            double s = 0.0;
            const std::size_t k = locate.nearest(x, y, &s);
            reach[k] = std::max(reach[k], std::hypot(x - G.seed_x[k], y - (G.seed_y[k] + s)));
        }

    // 2. Lattice sites kept in their own cell.
    std::vector<Site> sites;
    // The wall layer: `wall_layer_columns` columns of the flyer-orientation lattice (rows along y, the first
    // column d/2 from the wall, as build_wall_impact), grain id = number of grains; the grains start behind it.
    const double dxc = 0.5 * std::sqrt(3.0) * d;
    const double x_layer = q.wall_layer_columns > 0 ? static_cast<double>(q.wall_layer_columns) * dxc + 0.5 * d - 0.5 * dxc : 0.0;
    if (q.wall_layer_columns > 0) {
        const double rows = W / d;
        if (std::abs(rows - std::round(rows)) > 1e-9 * rows)
            throw InputError(fmt::format("polycrystal: a wall layer needs a width that is a whole number of d ({} m is {} d)", W, rows));
        for (std::size_t col = 0; col < q.wall_layer_columns; ++col)
            for (long l = 0; l < std::lround(rows); ++l) {
                const double x = 0.5 * d + static_cast<double>(col) * dxc;
                const double y = (static_cast<double>(l) + 0.25 + (col % 2 ? 0.5 : 0.0)) * d;
                // Depth: the layer is kept against any grain site (removal goes shallowest first).
                sites.push_back({x, y, static_cast<std::int32_t>(ng), 1e300});
            }
    }
    for (std::size_t k = 0; k < ng; ++k) {
        const double t = G.angle_deg[k] * kPi / 180.0;
        const double a1x = d * std::cos(t), a1y = d * std::sin(t);
        const double a2x = d * std::cos(t + kPi / 3), a2y = d * std::sin(t + kPi / 3);
        const double R = reach[k] + 2.0 * d;
        const long nmax = static_cast<long>(std::ceil(R / (0.5 * std::sqrt(3.0) * d))) + 1;
        for (long n2 = -nmax; n2 <= nmax; ++n2)
            for (long n1 = -2 * nmax; n1 <= 2 * nmax; ++n1) {
                const double x = G.seed_x[k] + static_cast<double>(n1) * a1x + static_cast<double>(n2) * a2x;
                const double y = G.seed_y[k] + static_cast<double>(n1) * a1y + static_cast<double>(n2) * a2y;
                if (x - r < 0.0 || x + r > L || x < x_layer) continue;
                // |site - seed| > R, with hypot only where the squared distance cannot tell.
                const double ux = x - G.seed_x[k], uy = y - G.seed_y[k], u2 = ux * ux + uy * uy;
                if (u2 > R * R * (1.0 + 1e-9) || (u2 >= R * R * (1.0 - 1e-9) && std::hypot(ux, uy) > R)) continue;
                double s = 0.0;
                if (locate.nearest(x, y, &s) != k || s != 0.0) continue;
                sites.push_back({x, y, static_cast<std::int32_t>(k), locate.distance_to_boundary(x, y, k)});
            }
    }
    m.lattice_elements = sites.size();

    // 3. Overlaps across boundaries: shallowest first, drop a site that still overlaps a kept one.
    const std::vector<std::uint8_t> alive = overlap_survivors(sites, q, h);
    std::vector<Disc> discs;
    std::vector<std::int32_t> disc_grain;
    const Box box{0.0, W, true};
    for (std::size_t i = 0; i < sites.size(); ++i)
        if (alive[i]) {
            discs.push_back({sites[i].x, box.wrap_y(sites[i].y), r});
            disc_grain.push_back(sites[i].grain);
        }
    m.removed_overlaps = sites.size() - discs.size();
    std::vector<Site>().swap(sites);

    // 4.-7. Fillers, assembly, bonds; then repair: an element whose bonds do not span the plane well has no
    // usable deformation gradient (its J, hence its pressure, is ill-conditioned or undefined; dem/diagnostics.hpp),
    // so it is removed and the hole refilled, a few passes.
    std::vector<std::uint8_t> is_filler(discs.size(), 0);
    Configuration bonded = empty_configuration(0.0, W, true, d, h, q.density);
    for (int pass = 0;; ++pass) {
        const GapFillResult fill = fill_gaps(discs, L, W, 0.5 * q.filler_ratio * d, r);
        for (const Disc& f : fill.fillers) {
            double s = 0.0;
            discs.push_back(f);
            disc_grain.push_back(static_cast<std::int32_t>(locate.nearest(f.x, f.y, &s)));
            is_filler.push_back(1);
        }
        m.largest_remaining_hole = fill.largest_remaining;
        bond_discs(bonded, q, discs);
        const std::vector<std::size_t> weak = weakly_bonded(bonded);
        m.weakly_bonded = weak.size();
        if (weak.empty() || pass == kRepairPasses) break;
        std::vector<std::uint8_t> drop(discs.size(), 0);
        for (auto i : weak) drop[i] = 1;
        std::size_t w = 0;
        for (std::size_t i = 0; i < discs.size(); ++i)
            if (!drop[i]) {
                discs[w] = discs[i];
                disc_grain[w] = disc_grain[i];
                is_filler[w] = is_filler[i];
                ++w;
            }
        m.repaired += discs.size() - w;
        discs.resize(w);
        disc_grain.resize(w);
        is_filler.resize(w);
    }
    // Masses, distances and flags of the final elements only (the repair looks at bonds alone).
    BondList bonds = std::move(bonded.bonds);
    bonded = Configuration{};  // its memory back before the model's is taken
    place_elements(m, q, discs, disc_grain, std::move(bonds), h);
    finish_model(m, q, locate, is_filler, h);
    m.fillers = 0;
    for (auto f : m.filler) m.fillers += f;
    return m;
}

} // namespace shockdem::dem
