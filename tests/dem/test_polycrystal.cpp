// The polycrystal builder and its parts: power-cell areas, the gap filler, the Voronoi grains, the builder's
// invariants and its single-crystal path.
#include "dem/geometry/gap_filler.hpp"
#include "dem/geometry/polycrystal.hpp"
#include "dem/geometry/power_cells.hpp"

#include <catch2/catch.hpp>

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

using namespace shockdem;

namespace {
constexpr double sqrt3 = 1.7320508075688772;
constexpr double d = 9e-6;

dem::PolycrystalParams small_model() {
    dem::PolycrystalParams p;
    p.length = 400e-6;
    p.width = 126e-6;  // 14 d: the wall layer tiles the period
    p.grains = 4;  // mean size 110 um
    p.seed = 3;
    p.density = 7870.0;
    p.impact_speed = 700.0;
    return p;
}
// A perfect periodic lattice (rows along y) of `columns` x `rows` element diameters, from the wall-impact builder.
dem::Configuration perfect_lattice(double columns, double rows) {
    dem::WallImpactParams w;
    w.length = columns * d;
    w.width = rows * d;
    w.density = 7870.0;
    return dem::build_wall_impact(w);
}
} // namespace

TEST_CASE("power cells of a perfect periodic lattice are the hexagon (sqrt3/2) d^2", "[dem][polycrystal]") {
    const auto c = perfect_lattice(20, 6);
    const auto& p = c.particles;
    double xmin = 1e9, xmax = -1e9;
    for (std::size_t i = 0; i < p.size(); ++i) {
        xmin = std::min(xmin, p.x[i]);
        xmax = std::max(xmax, p.x[i]);
    }
    const auto a = dem::power_cell_areas(p, c.box, 0.0, xmax + 0.25 * sqrt3 * d, 2 * d);
    // Interior columns (more than a column spacing from either end): exactly the hexagon, to round-off.
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.x[i] > xmin + d && p.x[i] < xmax - d) CHECK(a[i] == Approx(0.5 * sqrt3 * d * d).epsilon(1e-12));
}

TEST_CASE("the gap filler puts a full element back into a vacancy", "[dem][polycrystal]") {
    // A vacancy of a perfect lattice: its largest clearance is d/2 at the missing site, touching six neighbours.
    const auto c = perfect_lattice(12, 6);
    const auto& p = c.particles;
    const std::size_t gone = p.size() / 2 + 1;
    std::vector<dem::Disc> discs;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (i != gone) discs.push_back({p.x[i], p.y[i], p.radius[i]});
    double xmax = 0;
    for (double x : p.x) xmax = std::max(xmax, x);
    const auto r = dem::fill_gaps(discs, xmax + 0.5 * d, c.box.Ly(), 0.25 * d, 0.5 * d);
    REQUIRE(r.fillers.size() == 1);
    // Position to ~1e-7 d (the compass search's end step, Newton's tolerance is finer).
    CHECK(r.fillers[0].x == Approx(p.x[gone]).margin(1e-6 * d));
    CHECK(r.fillers[0].y == Approx(p.y[gone]).margin(1e-6 * d));
    CHECK(r.fillers[0].r == Approx(0.5 * d).epsilon(1e-9));
    // Nothing admitting r_min = 0.25 d is left; the lattice's own interstices (2/sqrt3 - 1)/2 d = 0.077 d remain.
    CHECK(r.largest_remaining < 0.25 * d);
    CHECK(r.largest_remaining > 0.07 * d);
}

TEST_CASE("the gap filler finds the disc tangent to three discs (Apollonius)", "[dem][polycrystal]") {
    // Three touching unit discs (centres on a triangle of side 2): the closed hole between them holds the disc of
    // radius 2/sqrt3 - 1 (circumradius minus 1) at the centroid. The open strip around is filled too (capped at
    // r_max), which cannot reach into the closed hole.
    const double s = 2.0;
    std::vector<dem::Disc> discs = {{5.0, 5.0, 1.0}, {5.0 + s, 5.0, 1.0}, {5.0 + 0.5 * s, 5.0 + 0.5 * sqrt3 * s, 1.0}};
    const auto r = dem::fill_gaps(discs, 12.0, 12.0, 0.1, 0.2);
    REQUIRE(!r.fillers.empty());
    bool found = false;
    for (const auto& f : r.fillers)
        if (std::hypot(f.x - (5.0 + 0.5 * s), f.y - (5.0 + 0.5 * s / sqrt3)) < 0.05) {
            found = true;
            CHECK(f.r == Approx(2.0 / sqrt3 - 1.0).epsilon(1e-9));
        }
    CHECK(found);
}

TEST_CASE("the polycrystal builder keeps its invariants", "[dem][polycrystal]") {
    const auto q = small_model();
    const auto m = dem::build_polycrystal(q);
    const auto& p = m.config.particles;
    REQUIRE(p.size() > 400);
    CHECK(m.grains.size() == 4);
    CHECK(m.fillers > 0);
    // Masses: the power cells tile the rectangle (round-off of ~N polygon areas).
    double mass = 0;
    for (double mi : p.mass) mass += mi;
    CHECK(mass == Approx(q.density * q.length * q.width * d).epsilon(1e-9));
    // Interior elements have the lattice cell; fillers are no smaller than the ratio and no larger than d.
    std::size_t interior = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        CHECK(p.radius[i] >= 0.5 * q.filler_ratio * d * (1 - 1e-12));
        CHECK(p.radius[i] <= 0.5 * d * (1 + 1e-12));
        CHECK(p.x[i] - p.radius[i] >= -1e-12 * d);
        CHECK(p.x[i] + p.radius[i] <= q.length + 1e-12 * d);
        CHECK(p.vx[i] == -q.impact_speed);
        // Away from boundaries, the wall layer (3 columns, 30 um) and the free end, the perfect lattice's cell.
        if (!m.boundary[i] && m.boundary_distance[i] > 2 * d && p.x[i] > 50e-6 && p.x[i] < q.length - 2 * d) {
            ++interior;
            CHECK(p.cell_area[i] == Approx(0.5 * sqrt3 * d * d).epsilon(1e-9));
        }
    }
    CHECK(interior > p.size() / 3);  // 4 grains of ~110 um: most elements are more than 2 d inside
    // Bonds: strain within the tolerance, and every bond across grains marks both ends as boundary elements.
    for (std::size_t b = 0; b < m.config.bonds.size(); ++b) {
        const auto i = m.config.bonds.i[b], j = m.config.bonds.j[b];
        const double s = std::hypot(m.config.bonds.ref_dx[b], m.config.bonds.ref_dy[b]) / (p.radius[i] + p.radius[j]);
        CHECK(std::abs(s - 1.0) <= q.gap_tolerance * (1 + 1e-9));
        if (p.grain[i] != p.grain[j]) CHECK((m.boundary[i] && m.boundary[j]));
    }
    CHECK(m.cross_boundary_bonds > 0);
}

TEST_CASE("the same seed gives the same polycrystal bit for bit and another seed another", "[dem][polycrystal]") {
    const auto a = dem::build_polycrystal(small_model());
    const auto b = dem::build_polycrystal(small_model());
    REQUIRE(a.config.particles.size() == b.config.particles.size());
    CHECK(a.config.particles.x == b.config.particles.x);
    CHECK(a.config.particles.y == b.config.particles.y);
    CHECK(a.config.particles.mass == b.config.particles.mass);
    CHECK(a.config.bonds.i == b.config.bonds.i);
    auto q = small_model();
    q.seed = 4;
    const auto c = dem::build_polycrystal(q);
    CHECK(c.grains.seed_x != a.grains.seed_x);
}

TEST_CASE("one grain is the wall-impact lattice exactly", "[dem][polycrystal]") {
    auto q = small_model();
    q.grains = 1;
    q.fixed_angle_deg = 30.0;
    q.width = 27e-6;
    const auto m = dem::build_polycrystal(q);
    dem::WallImpactParams w;
    w.length = q.length;
    w.width = q.width;
    w.density = q.density;
    w.impact_speed = q.impact_speed;
    const auto c = dem::build_wall_impact(w);
    CHECK(m.config.particles.x == c.particles.x);
    CHECK(m.config.particles.mass == c.particles.mass);
    CHECK(m.config.bonds.i == c.bonds.i);
    CHECK(m.fillers == 0);
}

TEST_CASE("bad grain parameters are input errors", "[dem][polycrystal]") {
    auto q = small_model();
    q.grains = 0;
    CHECK_THROWS_AS(dem::build_polycrystal(q), InputError);
    q = small_model();
    q.grains = 200;  // mean size 15.5 um < 2 d
    CHECK_THROWS_WITH(dem::build_polycrystal(q), Catch::Contains("below two element diameters"));
    q = small_model();
    q.filler_ratio = 1.0;
    CHECK_THROWS_AS(dem::build_polycrystal(q), InputError);
    q.filler_ratio = 0.1;  // would fill the lattice's own interstices
    CHECK_THROWS_AS(dem::build_polycrystal(q), InputError);
}

namespace {
// Brute-force references for the builder's pruned searches: every disc, every grid point, every bisector.
double brute_clearance(const std::vector<dem::Disc>& discs, double L, double W, double x, double y, double cap) {
    double c = std::min({cap, x, L - x});
    for (const auto& d : discs) {
        double v = y - d.y;  // minimum image, as the filler's grid does
        if (v > 0.5 * W) v -= W;
        else if (v < -0.5 * W) v += W;
        c = std::min(c, std::hypot(x - d.x, v) - d.r);
    }
    return c;
}
double brute_largest_clearance(const std::vector<dem::Disc>& discs, double L, double W, double spacing, double cap) {
    double best = 0.0;
    const long nx = static_cast<long>(std::floor(L / spacing)), ny = static_cast<long>(std::floor(W / spacing));
    for (long i = 0; i <= nx; ++i)
        for (long j = 0; j < ny; ++j)
            best = std::max(best, brute_clearance(discs, L, W, static_cast<double>(i) * spacing,
                                                  (static_cast<double>(j) + 0.5) * spacing, cap));
    return best;
}
// Discs of radius in [rlo, rhi] at random places in [0, L] x [0, W) (overlaps allowed: the searches must not care).
std::vector<dem::Disc> random_discs(std::size_t n, double L, double W, double rlo, double rhi, std::uint64_t seed) {
    dem::SeededUniform u(seed);
    std::vector<dem::Disc> out;
    for (std::size_t k = 0; k < n; ++k) {
        const double r = rlo + (rhi - rlo) * u.next();
        out.push_back({r + (L - 2 * r) * u.next(), W * u.next(), r});
    }
    return out;
}
} // namespace

TEST_CASE("the grain locator gives the brute-force Voronoi answers bit for bit, ties included", "[dem][polycrystal]") {
    struct Set { double L, W; std::size_t count; std::uint64_t seed; };
    for (const Set& s : {Set{3240e-6, 540e-6, 94, 1}, Set{3240e-6, 540e-6, 384, 2}, Set{400e-6, 126e-6, 4, 3},
                         Set{400e-6, 126e-6, 2, 5}, Set{100e-6, 50e-6, 1, 7}}) {
        const auto g = dem::random_voronoi_grains(s.L, s.W, s.count, s.seed);
        const dem::GrainLocator locate(g);
        dem::SeededUniform u(s.seed + 100);
        std::size_t mismatches = 0;
        for (int q = 0; q < 20000; ++q) {
            // Inside the box mostly, some well outside it (lattice sites are tried up to a grain's reach away).
            const double x = (-0.2 + 1.4 * u.next()) * s.L, y = (-0.6 + 2.2 * u.next()) * s.W;
            double s_brute = 0.0, s_fast = 0.0;
            const std::size_t k_brute = g.nearest(x, y, &s_brute), k_fast = locate.nearest(x, y, &s_fast);
            mismatches += k_brute != k_fast || s_brute != s_fast;
            const double d_brute = g.distance_to_boundary(x, y, k_brute, s_brute);
            const double d_fast = locate.distance_to_boundary(x, y, k_brute, s_brute);
            mismatches += !(d_brute == d_fast);
        }
        CHECK(mismatches == 0);
    }
    // Exact ties (binary-exact coordinates): the lower grain, then the image order 0, +W, -W, as the brute loop.
    dem::VoronoiGrains t;
    t.length = 8.0;
    t.width = 4.0;
    t.seed_x = {1.0, 3.0, 5.0, 3.0};
    t.seed_y = {1.0, 1.0, 1.0, 3.0};
    t.angle_deg = {0, 0, 0, 0};
    const dem::GrainLocator locate(t);
    std::size_t mismatches = 0, ties = 0;
    for (double x = -1.0; x <= 9.0; x += 0.5)
        for (double y = -3.0; y <= 7.0; y += 0.5) {
            double s_brute = 0.0, s_fast = 0.0;
            const std::size_t k_brute = t.nearest(x, y, &s_brute), k_fast = locate.nearest(x, y, &s_fast);
            mismatches += k_brute != k_fast || s_brute != s_fast;
            mismatches += !(t.distance_to_boundary(x, y, k_brute, s_brute) == locate.distance_to_boundary(x, y, k_brute, s_brute));
            ties += t.distance_to_boundary(x, y, k_brute, s_brute) == 0.0;
        }
    CHECK(mismatches == 0);
    CHECK(ties > 20);  // the grid really holds points on bisectors (equidistant seeds)
}

// A jammed packing: a perfect lattice (rows along y) with every radius shrunk by a random 0-20 %, so the largest
// clearance lies in one interstice, below the cap, and mostly between the points of any coarser sample.
std::vector<dem::Disc> jammed_lattice(double columns, double rows, std::uint64_t seed, double& length, double& width) {
    const auto c = perfect_lattice(columns, rows);
    dem::SeededUniform u(seed);
    std::vector<dem::Disc> out;
    length = 0;
    for (std::size_t i = 0; i < c.particles.size(); ++i) {
        out.push_back({c.particles.x[i], c.particles.y[i], c.particles.radius[i] * (0.8 + 0.2 * u.next())});
        length = std::max(length, c.particles.x[i] + 0.5 * d);
    }
    width = c.box.Ly();
    return out;
}

TEST_CASE("the gap filler's pruned search places the exhaustive search's fillers bit for bit", "[dem][polycrystal]") {
    auto same = [](const dem::GapFillResult& a, const dem::GapFillResult& b) {
        bool eq = a.fillers.size() == b.fillers.size() && a.candidates == b.candidates &&
                  a.largest_remaining == b.largest_remaining;
        for (std::size_t k = 0; eq && k < a.fillers.size(); ++k)
            eq = a.fillers[k].x == b.fillers[k].x && a.fillers[k].y == b.fillers[k].y && a.fillers[k].r == b.fillers[k].r;
        return eq;
    };
    // Random discs (overlaps, large holes capped at r_max, the x ends and the periodic seam all in play).
    const double L = 120e-6, W = 60e-6;
    for (const std::uint64_t seed : {11, 12}) {
        const auto discs = random_discs(60, L, W, 2e-6, 4.5e-6, seed);
        const auto fast = dem::fill_gaps(discs, L, W, 1.2e-6, 4.5e-6), plain = dem::fill_gaps_exhaustive(discs, L, W, 1.2e-6, 4.5e-6);
        CHECK(fast.fillers.size() > 10);
        CHECK(same(fast, plain));
    }
    // Grain boundaries: the small polycrystal's lattice sites less its fillers (so every boundary gap is open again).
    const auto m = dem::build_polycrystal(small_model());
    std::vector<dem::Disc> sites;
    for (std::size_t i = 0; i < m.config.particles.size(); ++i)
        if (!m.filler[i]) sites.push_back({m.config.particles.x[i], m.config.particles.y[i], m.config.particles.radius[i]});
    const auto q = small_model();
    const auto fast = dem::fill_gaps(sites, q.length, q.width, 0.25 * d, 0.5 * d);
    const auto plain = dem::fill_gaps_exhaustive(sites, q.length, q.width, 0.25 * d, 0.5 * d);
    CHECK(fast.fillers.size() > 20);
    CHECK(same(fast, plain));
    // A jammed lattice: no hole takes a filler, the remaining hole comes from the search over every point.
    double Lj = 0, Wj = 0;
    const auto jam = jammed_lattice(12, 6, 5, Lj, Wj);
    const auto fj = dem::fill_gaps(jam, Lj, Wj, 0.3 * d, 0.5 * d), pj = dem::fill_gaps_exhaustive(jam, Lj, Wj, 0.3 * d, 0.5 * d);
    CHECK(same(fj, pj));
}

TEST_CASE("the largest clearance and the filler's remaining hole are the brute-force maxima bit for bit", "[dem][polycrystal]") {
    // A jammed lattice: the maximum is one interstice's, below the cap, found past the coarse sample's bound.
    double Lj = 0, Wj = 0;
    for (const std::uint64_t seed : {1, 2, 3}) {
        const auto jam = jammed_lattice(12, 6, seed, Lj, Wj);
        for (const double spacing : {0.07 * d, 0.031 * d})
            CHECK(dem::largest_clearance(jam, Lj, Wj, spacing, 0.5 * d) == brute_largest_clearance(jam, Lj, Wj, spacing, 0.5 * d));
    }
    // Random discs (some overlapping, some clear holes), the strip's ends and the periodic seam all in play.
    const double L = 120e-6, W = 60e-6;
    const auto discs = random_discs(60, L, W, 2e-6, 4.5e-6, 11);
    for (const double spacing : {0.6e-6, 0.25e-6})
        CHECK(dem::largest_clearance(discs, L, W, spacing, 4.5e-6) == brute_largest_clearance(discs, L, W, spacing, 4.5e-6));
    // The filler: its live points are lowered disc by disc as fillers go in; the largest hole it reports is the
    // maximum over the whole grid with every filler in place.
    const double r_min = 1.2e-6, r_max = 4.5e-6;
    const auto fill = dem::fill_gaps(discs, L, W, r_min, r_max);
    REQUIRE(!fill.fillers.empty());
    std::vector<dem::Disc> all = discs;
    all.insert(all.end(), fill.fillers.begin(), fill.fillers.end());
    CHECK(fill.largest_remaining == brute_largest_clearance(all, L, W, 0.5 * r_min, r_max));
    // Every filler touches no disc more than round-off deep, and nothing admitting r_min is left (grid guarantee).
    for (std::size_t k = 0; k < fill.fillers.size(); ++k) {
        const auto& f = fill.fillers[k];
        std::vector<dem::Disc> others = all;
        others.erase(others.begin() + static_cast<std::ptrdiff_t>(discs.size() + k));
        CHECK(brute_clearance(others, L, W, f.x, f.y, 1.0) >= f.r * (1 - 1e-9));
    }
    CHECK(fill.largest_remaining < r_min);
    // A perfect lattice leaves only its own interstices, below the filler's threshold: the fallback over every
    // grid point gives the brute-force maximum too.
    const auto c = perfect_lattice(10, 4);
    std::vector<dem::Disc> lattice;
    double xmax = 0;
    for (std::size_t i = 0; i < c.particles.size(); ++i) {
        lattice.push_back({c.particles.x[i], c.particles.y[i], c.particles.radius[i]});
        xmax = std::max(xmax, c.particles.x[i]);
    }
    const auto none = dem::fill_gaps(lattice, xmax + 0.5 * d, c.box.Ly(), 0.25 * d, 0.5 * d);
    CHECK(none.fillers.empty());
    CHECK(none.largest_remaining == brute_largest_clearance(lattice, xmax + 0.5 * d, c.box.Ly(), 0.125 * d, 0.5 * d));
}

TEST_CASE("power cells equal the cells clipped by every other element", "[dem][polycrystal]") {
    // The builder clips each cell only by the neighbours that can cut it; the reference clips by all elements.
    const auto m = dem::build_polycrystal(small_model());
    const auto& p = m.config.particles;
    const double L = small_model().length, W = small_model().width, reach = 2 * d;
    const auto areas = dem::power_cell_areas(p, m.config.box, 0.0, L, reach);
    struct P2 { double x, y; };
    std::size_t checked = 0;
    for (std::size_t i = 0; i < p.size(); i += 7) {
        const double lo = std::max(-reach, -p.x[i]), hi = std::min(reach, L - p.x[i]);
        std::vector<P2> poly = {{lo, -reach}, {hi, -reach}, {hi, reach}, {lo, reach}}, next;
        for (std::size_t j = 0; j < p.size(); ++j) {
            if (j == i) continue;
            const double Dx = p.x[j] - p.x[i], Dy = m.config.box.min_image_dy(p.y[j] - p.y[i]);
            const double a = 2 * Dx, b = 2 * Dy, cc = Dx * Dx + Dy * Dy + p.radius[i] * p.radius[i] - p.radius[j] * p.radius[j];
            next.clear();
            for (std::size_t k = 0; k < poly.size(); ++k) {
                const P2 P = poly[k], Q = poly[(k + 1) % poly.size()];
                const double fp = a * P.x + b * P.y - cc, fq = a * Q.x + b * Q.y - cc;
                if (fp <= 0) next.push_back(P);
                if ((fp < 0) != (fq < 0) && fp != 0 && fq != 0) {
                    const double t = fp / (fp - fq);
                    next.push_back({P.x + t * (Q.x - P.x), P.y + t * (Q.y - P.y)});
                }
            }
            poly.swap(next);
        }
        double s = 0;
        for (std::size_t k = 0; k < poly.size(); ++k)
            s += poly[k].x * poly[(k + 1) % poly.size()].y - poly[(k + 1) % poly.size()].x * poly[k].y;
        // Another clipping order rounds differently: ~1e-15 relative per clip, a few dozen clips.
        CHECK(areas[i] == Approx(0.5 * std::abs(s)).epsilon(1e-11));
        ++checked;
    }
    CHECK(checked > 50);
    double total = 0;
    for (double a : areas) total += a;
    CHECK(total == Approx(L * W).epsilon(1e-9));
}
