// The contact rebuild (Simulation::rebuild_contacts: cell grid, blocks of elements, gaps kept per block and
// shared across blocks) against a brute-force O(N^2) search on a jittered flyer plate with a third of its
// bonds removed (so that unbonded neighbours touch), before and after the impact: the same candidate pairs
// for every element, and bit for bit the same reaches.
#include "dem/simulation.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

using namespace shockdem;

namespace {

constexpr double sqrt3 = 1.7320508075688772;

// Plates of several thousand elements (the search works in blocks of 4096: pairs across a block boundary are
// in), jittered by up to 4 % of d, with every third bond removed.
dem::Configuration jittered_flyer() {
    dem::FlyerPlateParams fp;
    fp.density = 7870.0;
    fp.diameter = 9e-6;
    fp.angle_deg = 0.0;
    fp.flyer_length = 60.0 * fp.diameter;
    fp.target_length = fp.flyer_length;
    fp.width = 40.0 * sqrt3 * fp.diameter;
    fp.impact_speed = 800.0;
    dem::Configuration c = dem::build_flyer_plate(fp);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> jitter(-0.04 * c.diameter, 0.04 * c.diameter);
    for (std::size_t i = 0; i < c.particles.size(); ++i) {
        c.particles.x[i] += jitter(rng);
        c.particles.y[i] = c.box.wrap_y(c.particles.y[i] + jitter(rng));
    }
    dem::BondList kept;
    for (std::size_t b = 0; b < c.bonds.size(); ++b) {
        if (b % 3 == 0) continue;
        kept.i.push_back(c.bonds.i[b]);
        kept.j.push_back(c.bonds.j[b]);
        kept.ref_dx.push_back(c.bonds.ref_dx[b]);
        kept.ref_dy.push_back(c.bonds.ref_dy[b]);
    }
    kept.damping.assign(kept.i.size(), 0.0);
    c.bonds = std::move(kept);
    return c;
}

struct Expected {
    std::vector<std::vector<std::uint32_t>> partners;  // per i: the candidates j > i, increasing
    std::vector<double> reach;
};

// Every pair i < j that is not bonded and closer than r_i + r_j + range (minimum image), at the positions and
// radii of the last rebuild: a candidate if its gap is below the skin, else the gap lowers both reaches.
Expected brute_force(const dem::Simulation& sim) {
    const dem::ContactList& c = sim.contacts();
    const dem::Box& box = sim.box();
    const std::size_t n = c.x_ref.size();
    const double d = sim.diameter(), skin = sim.params().skin_fraction * d;
    double range = std::max(skin, sim.params().margin_fraction * d);
    double rmax = 0.0;
    for (double r : c.radius_ref) rmax = std::max(rmax, r);
    if (box.periodic_y) range = std::max(skin, std::min(range, 0.5 * box.Ly() - 2.0 * rmax));
    std::set<std::pair<std::uint32_t, std::uint32_t>> bonded;
    for (std::size_t b = 0; b < sim.bonds().size(); ++b)
        bonded.insert(std::minmax(sim.bonds().i[b], sim.bonds().j[b]));
    Expected e{std::vector<std::vector<std::uint32_t>>(n), std::vector<double>(n, range)};
    const auto& x = c.x_ref;
    const auto& y = c.y_ref;
    const auto& r = c.radius_ref;
    for (std::uint32_t i = 0; i < n; ++i)
        for (std::uint32_t j = i + 1; j < n; ++j) {
            const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
            const double rc = r[i] + r[j] + range;
            if (!(dx * dx + dy * dy < rc * rc) || bonded.count({i, j})) continue;
            const double g = std::sqrt(dx * dx + dy * dy) - r[i] - r[j];
            if (g < skin) {
                e.partners[i].push_back(j);
            } else {
                e.reach[i] = std::min(e.reach[i], g);
                e.reach[j] = std::min(e.reach[j], g);
            }
        }
    for (double& v : e.reach) v *= 0.5;
    return e;
}

void require_brute_force_list(const dem::Simulation& sim) {
    const dem::ContactList& c = sim.contacts();
    const Expected e = brute_force(sim);
    const std::size_t n = e.partners.size();
    REQUIRE(std::is_sorted(c.i.begin(), c.i.end()));
    std::vector<std::vector<std::uint32_t>> found(n);
    for (std::size_t k = 0; k < c.size(); ++k) found[c.i[k]].push_back(c.j[k]);
    std::size_t pairs = 0, mismatched = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::sort(found[i].begin(), found[i].end());
        mismatched += found[i] != e.partners[i];
        pairs += e.partners[i].size();
    }
    CHECK(mismatched == 0);
    CHECK(pairs == c.size());
    CHECK(pairs > n / 4);  // the removed bonds left touching neighbours: a real test
    CHECK(c.reach == e.reach);
    CHECK(c.min_reach == *std::min_element(e.reach.begin(), e.reach.end()));
}

} // namespace

TEST_CASE("the contact rebuild finds the brute-force search's pairs and reaches", "[dem][contacts]") {
    dem::Simulation sim(jittered_flyer(), test::iron_eos(), dem::SimulationParams{});
    REQUIRE(sim.particles().size() > 2 * 4096);
    const std::int64_t builds = sim.contacts().builds;
    require_brute_force_list(sim);  // the build at construction
    sim.advance(300);
    CHECK(sim.contacts().builds > builds);  // the impact moved elements beyond their reach
    require_brute_force_list(sim);
}
