// Lattice builders, masses, bonds and the cell-list neighbour search.
#include "dem/cell_list.hpp"
#include "dem/geometry/lattice.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>

using namespace shockdem;

namespace {
constexpr double sqrt3 = 1.7320508075688772;
}

TEST_CASE("the study's flyer plate has 821 columns x 3 rows per plate and cell-area masses", "[dem][lattice]") {
    dem::FlyerPlateParams fp;
    fp.density = 7870.0;
    const auto c = dem::build_flyer_plate(fp);
    const auto& p = c.particles;
    REQUIRE(p.size() == 4926);  // spec §5: 821 columns x 3 rows x 2 plates
    CHECK(std::count(p.body.begin(), p.body.end(), 0) == 2463);
    // Mass from the lattice cell area (sqrt3/2) d^2 h with h = d, not the disc area pi d^2/4.
    const double d = 9e-6;
    CHECK(p.mass[0] == Approx(7870.0 * 0.5 * sqrt3 * d * d * d).epsilon(1e-14));
    // Total mass = rho0 * plate area * h: 821 columns of pitch d cos30 fill 6398.9 um of the 6400 um.
    double m = 0;
    for (double mi : p.mass) m += mi;
    CHECK(m == Approx(7870.0 * 2 * 821 * 0.5 * sqrt3 * d * 27e-6 * d).epsilon(1e-12));
    // Flyer moves at the impact speed, target at rest.
    CHECK(p.vx[0] == 500.0);
    CHECK(p.vx.back() == 0.0);
    // Every element of a periodic strip of three rows has six bonds except the two end columns (four);
    // none crosses the flyer/target interface.
    std::vector<int> coord(p.size(), 0);
    for (std::size_t b = 0; b < c.bonds.size(); ++b) {
        CHECK(p.body[c.bonds.i[b]] == p.body[c.bonds.j[b]]);
        ++coord[c.bonds.i[b]];
        ++coord[c.bonds.j[b]];
        const double l = std::hypot(c.bonds.ref_dx[b], c.bonds.ref_dy[b]);
        CHECK(l == Approx(d).epsilon(1e-12));
    }
    CHECK(coord[3 * 400] == 6);
    CHECK(coord[0] == 4);
    CHECK(c.bonds.size() == 2 * (821 * 3 * 6 - 2 * 3 * 2) / 2);  // six per element, two fewer in each end column
    // The interface pairs (last flyer column, first target column) sit exactly at rest length d.
    const std::size_t last = 2462, first = 2463;
    const double dx = p.x[first] - p.x[last];
    double best = 1e9;
    for (std::size_t j = first; j < first + 3; ++j) {
        double dy = p.y[j] - p.y[last];
        dy = c.box.min_image_dy(dy);
        best = std::min(best, std::hypot(p.x[j] - p.x[last], dy));
    }
    CHECK(dx == Approx(0.5 * sqrt3 * d).epsilon(1e-12));
    CHECK(best == Approx(d).epsilon(1e-12));
}

TEST_CASE("a bonded flyer-plate interface adds the interface pairs as bonds at rest length, nothing else", "[dem][lattice]") {
    dem::FlyerPlateParams fp;
    fp.density = 7870.0;
    fp.flyer_length = 90e-6;
    fp.target_length = 180e-6;
    const auto contact = dem::build_flyer_plate(fp);
    fp.bonded_interface = true;
    const auto bonded = dem::build_flyer_plate(fp);
    const auto& p = bonded.particles;
    REQUIRE(p.size() == contact.particles.size());
    CHECK(p.x == contact.particles.x);
    CHECK(p.vx == contact.particles.vx);
    // Rows along y: each of the 3 sites of the flyer's last column touches 2 sites of the target's first column.
    REQUIRE(bonded.bonds.size() == contact.bonds.size() + 6);
    std::size_t across = 0;
    for (std::size_t b = 0; b < bonded.bonds.size(); ++b) {
        const auto i = bonded.bonds.i[b], j = bonded.bonds.j[b];
        if (p.body[i] == p.body[j]) continue;
        ++across;
        CHECK(std::hypot(bonded.bonds.ref_dx[b], bonded.bonds.ref_dy[b]) == Approx(9e-6).epsilon(1e-12));
        CHECK(p.body[i] == 0);  // the flyer's elements come first (ids ascending)
    }
    CHECK(across == 6);
}

TEST_CASE("the wall set-up moves one body left and starts d/2 from the wall", "[dem][lattice]") {
    dem::WallImpactParams wp;
    wp.density = 7870.0;
    wp.length = 300e-6;
    const auto c = dem::build_wall_impact(wp);
    const auto& p = c.particles;
    CHECK(*std::min_element(p.x.begin(), p.x.end()) == Approx(4.5e-6).epsilon(1e-12));
    CHECK(p.vx[5] == -500.0);
}

TEST_CASE("a periodic strip must tile its period", "[dem][lattice]") {
    auto c = dem::empty_configuration(0.0, 20e-6, true, 9e-6, 9e-6, 7870.0);
    dem::LatticeRectangle r;
    r.length = 100e-6;
    r.height = 20e-6;
    r.diameter = 9e-6;
    CHECK_THROWS_AS(dem::add_lattice_rectangle(c, r), InputError);
}

TEST_CASE("cell-list pair search equals the brute-force search, with periodic images", "[dem][cells]") {
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> ux(0.0, 200e-6), uy(0.0, 30e-6), ur(3e-6, 5e-6);
    for (int trial = 0; trial < 3; ++trial) {
        dem::Particles p;
        dem::Box box{0.0, trial == 2 ? 12e-6 : 30e-6, trial != 1};  // trial 2: fewer than 3 cells across y
        for (int i = 0; i < 400; ++i) p.add(ux(rng), box.wrap_y(uy(rng)), 0, 0, 1, 1, ur(rng), 0, 0, i, 300);
        const double extra = 2e-6;
        std::set<std::pair<std::uint32_t, std::uint32_t>> cells, brute;
        dem::for_each_close_pair(p, box, extra, [&](std::uint32_t i, std::uint32_t j, double, double) {
            CHECK(cells.insert({i, j}).second);  // no pair twice
        });
        for (std::uint32_t i = 0; i < p.size(); ++i)
            for (std::uint32_t j = i + 1; j < p.size(); ++j) {
                const double dx = p.x[j] - p.x[i], dy = box.min_image_dy(p.y[j] - p.y[i]);
                const double rc = p.radius[i] + p.radius[j] + extra;
                if (dx * dx + dy * dy < rc * rc) brute.insert({i, j});
            }
        CHECK(!brute.empty());
        CHECK(cells == brute);
    }
}
