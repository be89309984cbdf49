// The contact rebuild (Simulation::rebuild_contacts: cell grid, blocks of elements, gaps kept per block and
// shared across blocks) against a brute-force O(N^2) search on a jittered flyer plate with a third of its
// bonds removed (so that unbonded neighbours touch), before and after the impact: the same candidate pairs
// for every element, the same near pairs, and bit for bit the same reaches. The staleness check
// (ContactSearch::stale) against its promise: in a polycrystal's impact into a mirror wall, where grain-boundary
// gaps close, every touching pair is a candidate at every step; near pairs that close join the candidates
// without a rebuild; elements that move apart keep their list beyond their own reach.
#include "dem/geometry/polycrystal.hpp"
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
    std::set<std::pair<std::uint32_t, std::uint32_t>> near;  // the other pairs within the range
    std::vector<double> reach;
    double range = 0.0;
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
    Expected e{std::vector<std::vector<std::uint32_t>>(n), {}, std::vector<double>(n, range), range};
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
                e.near.insert({i, j});
                e.reach[i] = std::min(e.reach[i], g);
                e.reach[j] = std::min(e.reach[j], g);
            }
        }
    for (double& v : e.reach) v *= 0.5;
    return e;
}

// The list of the last rebuild, with the near pairs promoted since (ContactSearch::stale) moved from the near
// list to the candidates.
void require_brute_force_list(const dem::Simulation& sim) {
    const dem::ContactList& c = sim.contacts();
    const Expected e = brute_force(sim);
    const std::size_t n = e.partners.size();
    REQUIRE(std::is_sorted(c.i.begin(), c.i.end()));
    std::set<std::pair<std::uint32_t, std::uint32_t>> near;
    for (std::size_t k = 0; k < c.near_i.size(); ++k) near.insert({c.near_i[k], c.near_j[k]});
    CHECK(near.size() == c.near_i.size());  // no pair twice
    std::vector<std::vector<std::uint32_t>> found(n);
    std::size_t promoted = 0, stray = 0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const std::uint32_t i = c.i[k], j = c.j[k];
        if (std::binary_search(e.partners[i].begin(), e.partners[i].end(), j)) found[i].push_back(j);
        else if (e.near.count({i, j}) && !near.count({i, j})) ++promoted;
        else ++stray;
    }
    std::size_t pairs = 0, mismatched = 0;
    for (std::size_t i = 0; i < n; ++i) {
        std::sort(found[i].begin(), found[i].end());
        mismatched += found[i] != e.partners[i];
        pairs += e.partners[i].size();
    }
    CHECK(mismatched == 0);
    CHECK(stray == 0);
    CHECK(pairs + promoted == c.size());
    CHECK(pairs > n / 4);  // the removed bonds left touching neighbours: a real test
    CHECK(near.size() + promoted == e.near.size());
    for (const auto& q : near) CHECK(e.near.count(q) == 1);
    CHECK(c.reach == e.reach);
    CHECK(c.min_reach == *std::min_element(e.reach.begin(), e.reach.end()));
    CHECK(c.far_reach == 0.5 * e.range);
}

// Every non-bonded pair that touches now (l < r_i + r_j) must be a candidate, and every element across the
// mirror wall a wall candidate: what the list promises at each step (brute force over all pairs).
std::size_t missed_contacts(const dem::Simulation& sim) {
    const dem::Particles& p = sim.particles();
    const dem::ContactList& c = sim.contacts();
    const dem::Box& box = sim.box();
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed, bonded;
    for (std::size_t k = 0; k < c.size(); ++k) listed.insert({c.i[k], c.j[k]});
    for (std::size_t b = 0; b < sim.bonds().size(); ++b) bonded.insert(std::minmax(sim.bonds().i[b], sim.bonds().j[b]));
    const std::set<std::uint32_t> wall(c.wall.begin(), c.wall.end());
    std::size_t missed = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
        if (sim.params().wall.kind == dem::WallKind::Mirror && p.x[i] - p.radius[i] < sim.params().wall.x && !wall.count(i))
            ++missed;
        for (std::uint32_t j = i + 1; j < p.size(); ++j) {
            const double dx = p.x[j] - p.x[i], dy = box.min_image_dy(p.y[j] - p.y[i]);
            const double l = p.radius[i] + p.radius[j];
            if (dx * dx + dy * dy < l * l && !bonded.count({i, j}) && !listed.count({i, j})) ++missed;
        }
    }
    return missed;
}

// Two unbonded discs of one size, 0.3 d apart (surface to surface), moving along x at -v and +v.
dem::Simulation two_discs(double v) {
    constexpr double d = 9e-6;
    auto c = dem::empty_configuration(0.0, 100e-6, true, d, d, 7870.0);
    const double m = 7870.0 * 0.5 * sqrt3 * d * d * d;
    c.particles.add(40e-6, 50e-6, -v, 0.0, m, 0.5 * sqrt3 * d * d, 0.5 * d, 0, 0, 0, 300);
    c.particles.add(40e-6 + 1.3 * d, 50e-6, v, 0.0, m, 0.5 * sqrt3 * d * d, 0.5 * d, 1, 0, 1, 300);
    return dem::Simulation(std::move(c), test::iron_eos(), dem::SimulationParams{});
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

TEST_CASE("in a polycrystal's impact every touching pair is a contact candidate at every step", "[dem][contacts]") {
    const dem::PolycrystalParams q = test::small_polycrystal_params();
    dem::SimulationParams sp;
    sp.wall.kind = dem::WallKind::Mirror;
    sp.damping_fraction = 0.1;
    sp.bond_break_strain = 0.1;
    dem::Simulation sim(dem::build_polycrystal(q).config, test::iron_eos(), sp);
    REQUIRE(sim.particles().size() > 500);
    std::size_t missed = 0;
    const int steps = 600;  // the shock crosses ~0.3 of the body
    for (int s = 0; s < steps; ++s) {
        sim.step();
        missed += missed_contacts(sim);
    }
    CHECK(missed == 0);
    // The run exercised what it checks: grain-boundary pairs closed and joined the candidates between rebuilds,
    // and the list was kept for tens of steps (the body moves 0.015 d per step relative to the wall).
    CHECK(sim.contacts().promoted > 0);
    CHECK(sim.broken_bonds() > 0);
    CHECK(sim.contacts().builds < steps / 10);
    require_brute_force_list(sim);
}

TEST_CASE("discs that move apart keep their list beyond their own reach, and a closing pair joins the candidates",
          "[dem][contacts]") {
    constexpr double d = 9e-6;
    SECTION("apart") {
        dem::Simulation sim = two_discs(100.0);
        REQUIRE(sim.contacts().near_i.size() == 1);
        REQUIRE(sim.contacts().reach[0] == Approx(0.15 * d).epsilon(1e-12));
        const std::int64_t builds = sim.contacts().builds;
        // Each disc 0.3 d from its build position: twice its reach, below the far reach (0.35 d).
        while (sim.particles().x[1] - sim.contacts().x_ref[1] < 0.3 * d) sim.step();
        CHECK(sim.contacts().builds == builds);
        CHECK(sim.contacts().size() == 0);
        // Past the far reach a pair beyond the search range could have closed: rebuilt.
        while (sim.particles().x[1] - sim.contacts().x_ref[1] < 0.36 * d && sim.contacts().builds == builds) sim.step();
        CHECK(sim.contacts().builds == builds + 1);
    }
    SECTION("closing") {
        dem::Simulation sim = two_discs(-100.0);
        const std::int64_t builds = sim.contacts().builds;
        bool touched = false, missed = false;
        for (int s = 0; s < 2000 && !touched; ++s) {
            sim.step();
            touched = sim.particles().x[1] - sim.particles().x[0] < d;
            missed |= touched && sim.contacts().size() != 1;
        }
        REQUIRE(touched);
        CHECK_FALSE(missed);
        CHECK(sim.contacts().builds == builds);  // promoted, not rebuilt
        CHECK(sim.contacts().promoted == 1);
        CHECK(sim.contacts().near_i.empty());
    }
}

TEST_CASE("a cell grid cut in the whole model's frame visits a part's neighbours in the whole grid's order",
          "[dem][contacts][domain]") {
    // A decomposed simulation (dem/domain.hpp) sums an element's contacts in the order its search found them; each
    // process's grid holds only its part of the model, so it must cut its cells where the whole model's grid does.
    const dem::Configuration c = jittered_flyer();
    const dem::Particles& p = c.particles;
    const double d = c.diameter, extra = 0.7 * d;
    const dem::CellGrid whole(p, c.box, extra);
    double xmin = p.x[0], ymin = p.y[0], ymax = p.y[0], rmax = 0.0, xmid = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        xmin = std::min(xmin, p.x[i]);
        ymin = std::min(ymin, p.y[i]);
        ymax = std::max(ymax, p.y[i]);
        rmax = std::max(rmax, p.radius[i]);
        xmid += p.x[i] / static_cast<double>(p.size());
    }
    // The part: a slab of 20 d around the middle, in slot order (a monotone map, as the domain's global order).
    dem::Particles part;
    std::vector<std::size_t> slot;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (std::abs(p.x[i] - xmid) < 10.0 * d) slot.push_back(i);
    part.resize(slot.size());
    for (std::size_t k = 0; k < slot.size(); ++k) {
        part.x[k] = p.x[slot[k]];
        part.y[k] = p.y[slot[k]];
        part.radius[k] = p.radius[slot[k]];
    }
    const auto visits = [](const dem::CellGrid& g, std::size_t i, const std::vector<std::size_t>* map) {
        std::vector<std::size_t> seq;
        g.for_each_neighbour(i, [&](std::uint32_t j, double, double) { seq.push_back(map ? (*map)[j] : j); });
        return seq;
    };
    const auto mismatches = [&](const dem::GridFrame& frame) {
        dem::CellGrid g;
        g.build(part, c.box, extra, frame);
        int bad = 0, interior = 0;
        for (std::size_t k = 0; k < slot.size(); ++k) {
            if (std::abs(part.x[k] - xmid) > 5.0 * d) continue;  // every neighbour (within 2 r + extra < 2 d) is in the part
            ++interior;
            const auto a = visits(whole, slot[k], nullptr), b = visits(g, k, &slot);
            REQUIRE(!a.empty());
            bad += a != b;
        }
        REQUIRE(interior > 500);
        return bad;
    };
    CHECK(mismatches({true, xmin, ymin, ymax, rmax}) == 0);
    // Cut half a cell off (the part's own frame would be anywhere): some element's neighbours come in another order.
    CHECK(mismatches({true, xmin + 0.5 * (2.0 * rmax + extra), ymin, ymax, rmax}) > 0);
}
