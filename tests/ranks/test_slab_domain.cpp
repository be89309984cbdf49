// The decomposed simulation's code path on one process (ranks/slab_domain.hpp, a domain of one: every element owned,
// no ghosts): a Simulation built through the domain steps to the same bits as one built without it (the hooks of the
// step, the whole-model frame of the cell grid, the exact reductions), and refuses what it does not support yet. The
// same on 2 and 3 ranks is tests/cli/test_cli_mpi.cpp's (bench mechanics' state digest, the MPI build).
#include "../dem/dem_test_material.hpp"
#include "dem/geometry/polycrystal.hpp"
#include "dem/simulation.hpp"
#include "ranks/slab_domain.hpp"

#include <catch2/catch.hpp>

#include <cstring>

using namespace shockdem;

namespace {

// A small polycrystal into a mirror wall, damped, bonds breaking: contacts, near pairs and unequal radii.
dem::Configuration small_polycrystal() { return dem::build_polycrystal(test::small_polycrystal_params()).config; }

dem::SimulationParams impact_params() {
    dem::SimulationParams sp;
    sp.wall.kind = dem::WallKind::Mirror;
    sp.damping_fraction = 0.1;
    sp.bond_break_strain = 0.02;  // low, so that bonds break within the test's steps
    return sp;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

} // namespace

TEST_CASE("a simulation through a domain of one steps to the undecomposed bits", "[ranks][domain]") {
    const dem::Configuration whole = small_polycrystal();
    dem::Simulation plain(whole, test::iron_eos(), impact_params());
    ranks::SlabDomain domain(whole);
    REQUIRE(domain.ranks() == 1);
    dem::Simulation split(domain.owned_configuration(whole), test::iron_eos(), impact_params(), &domain);
    CHECK(domain.ghost_count() == 0);
    plain.advance(800);
    split.advance(800);
    REQUIRE(plain.broken_bonds() > 0);  // the breaking path was taken
    CHECK(split.broken_bonds() == plain.broken_bonds());
    CHECK(split.contacts().builds == plain.contacts().builds);
    const dem::Particles &a = plain.particles(), &b = split.particles();
    CHECK(same_bits(a.x, b.x));
    CHECK(same_bits(a.y, b.y));
    CHECK(same_bits(a.vx, b.vx));
    CHECK(same_bits(a.vy, b.vy));
    CHECK(same_bits(a.fx, b.fx));
    CHECK(same_bits(a.fy, b.fy));
    // The totals: owned elements and half of each pair per owned end, summed (here every element and pair, the
    // same terms in another order: within rounding, 1e-12 of the kinetic energy).
    const auto ta = plain.totals(), tb = split.totals();
    CHECK(tb.kinetic == Approx(ta.kinetic).epsilon(1e-12));
    CHECK(tb.potential == Approx(ta.potential).margin(1e-12 * ta.kinetic));
    CHECK(tb.dissipated == Approx(ta.dissipated).margin(1e-12 * ta.kinetic));
}

TEST_CASE("a decomposed simulation refuses the physics it does not support yet", "[ranks][domain]") {
    const dem::Configuration whole = small_polycrystal();
    ranks::SlabDomain domain(whole);
    dem::SimulationParams sp = impact_params();
    sp.plastic.enabled = true;
    sp.plastic.relaxation_time = 1e-8;
    CHECK_THROWS_AS(dem::Simulation(domain.owned_configuration(whole), test::iron_eos(), sp, &domain), InputError);
    dem::Simulation sim(domain.owned_configuration(whole), test::iron_eos(), impact_params(), &domain);
    CHECK_THROWS_AS(sim.advance_prescribed(1, {0.0, 1e6, 0.0}), InputError);
}
