// The polycrystal builder and its parts: power-cell areas, the gap filler, the Voronoi grains, the builder's
// invariants and its single-crystal path.
#include "dem/geometry/gap_filler.hpp"
#include "dem/geometry/polycrystal.hpp"
#include "dem/geometry/power_cells.hpp"

#include <catch2/catch.hpp>

#include "core/error.hpp"

#include <cmath>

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
