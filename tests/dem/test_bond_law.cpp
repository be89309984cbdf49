// Bond laws: closed forms, the shared contract every law must satisfy, the mixing rule, and Option A''s
// calibration checked against an independent lattice sum on real particles.
#include "dem/bond_law.hpp"
#include "dem/lattice_response.hpp"
#include "dem/simulation.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace shockdem;
using dem::BondLawKind;

namespace {

constexpr double sqrt3 = 1.7320508075688772;

// The contract every bond law shares (one test body, run against each law, OpenMM style).
void check_bond_law_contract(const dem::BondLaw& law, const thermo::MurnaghanEos& eos) {
    // phi(1) = 0: the rest length is force free (1e-6 Pa against phi scales of 1e10 Pa).
    CHECK(std::abs(dem::bond_value(law, 1.0, 0.0).phi) < 1e-6 * eos.B0_Pa);
    // Repulsive in compression, attractive in tension, over the table range.
    for (double s : {0.56, 0.7, 0.9, 0.99})
        CHECK(dem::bond_value(law, s, 0.0).phi > 0.0);
    for (double s : {1.01, 1.1, 1.3})
        CHECK(dem::bond_value(law, s, 0.0).phi < 0.0);
    // Energy is the integral of the force: -dPhi/ds = phi (central differences, h = 1e-5: error ~h^2 phi'' ~1e-10
    // relative to phi; 1e-6 leaves room for the spline's own cubic pieces).
    for (double s : {0.6, 0.75, 0.93, 1.05, 1.2}) {
        const double hs = 1e-5;
        const double dE = (dem::bond_energy(law, s + hs, 0.0) - dem::bond_energy(law, s - hs, 0.0)) / (2 * hs);
        const double phi = dem::bond_value(law, s, 0.0).phi;
        CHECK(-dE == Approx(phi).epsilon(1e-6));
        const double dphi = (dem::bond_value(law, s + hs, 0.0).phi - dem::bond_value(law, s - hs, 0.0).phi) / (2 * hs);
        CHECK(dem::bond_value(law, s, 0.0).dphi_ds == Approx(dphi).epsilon(1e-5));
    }
    CHECK(dem::bond_energy(law, 1.0, 0.0) == Approx(0.0).margin(1e-12 * eos.B0_Pa));
    // Rest stiffness is |phi'(1)|.
    CHECK(dem::bond_rest_stiffness(law) == Approx(-dem::bond_value(law, 1.0, 0.0).dphi_ds).epsilon(1e-12));
    // Small strain: the lattice is isotropic, sigma_xx at 0 and 30 deg agree to O(strain^2) (strain 1e-4: 1e-3 rel).
    const double a = 1.0 - 1e-4;
    const double s0 = dem::uniaxial_lattice_stress(law, 0.0, a).sxx, s30 = dem::uniaxial_lattice_stress(law, 30.0, a).sxx;
    CHECK(s0 == Approx(s30).epsilon(1e-3));
    // Mixing rule: phi(lambda) = (1 - lambda) phi(0) + lambda phi(1) exactly.
    for (double s : {0.7, 0.95, 1.1}) {
        const double p0 = dem::bond_value(law, s, 0.0).phi, p1 = dem::bond_value(law, s, 1.0).phi;
        CHECK(dem::bond_value(law, s, 0.3).phi == Approx(0.7 * p0 + 0.3 * p1).epsilon(1e-14));
    }
}

} // namespace

TEST_CASE("every bond law satisfies the shared contract", "[dem][bond_law]") {
    const auto m = test::iron_eos();
    SECTION("Option A") { check_bond_law_contract(dem::make_bond_law(test::law_params(BondLawKind::HydrostaticMurnaghan), m), m.parent); }
    SECTION("Option A' at 30 deg") { check_bond_law_contract(dem::make_bond_law(test::law_params(BondLawKind::UniaxialTabulated, 30), m), m.parent); }
    SECTION("Option A' at 0 deg") { check_bond_law_contract(dem::make_bond_law(test::law_params(BondLawKind::UniaxialTabulated, 0), m), m.parent); }
}

TEST_CASE("Option A matches its closed form and compresses isotropically along Murnaghan", "[dem][bond_law]") {
    const auto m = test::iron_eos();
    const auto law = dem::make_bond_law(test::law_params(BondLawKind::HydrostaticMurnaghan), m);
    const double B0 = m.parent.B0_Pa, beta = m.parent.beta;
    for (double s : {0.6, 0.8, 0.97, 1.0, 1.2}) {
        const double phi = s / sqrt3 * B0 * (std::pow(s, -2 * beta) - 1.0);
        CHECK(dem::bond_value(law, s, 0.0).phi == Approx(phi).epsilon(1e-13).margin(1e-3));
    }
    // The epsilon branch uses epsilon's B0 and beta.
    const double s = 0.8, B0e = m.product->B0_Pa, be = m.product->beta;
    CHECK(dem::bond_value(law, s, 1.0).phi == Approx(s / sqrt3 * B0e * (std::pow(s, -2 * be) - 1.0)).epsilon(1e-13));
    // Isotropic compression of the lattice: mean stress = p(V/V0) exactly (round-off), shear = 0.
    for (double a : {0.95, 0.85, 0.7}) {
        const auto st = dem::isotropic_lattice_stress(law, a);
        CHECK(0.5 * (st.sxx + st.syy) == Approx(m.parent.pressure_at_ratio(a)).epsilon(1e-12));
        CHECK(st.sxx == Approx(st.syy).epsilon(1e-12));
        CHECK(std::abs(st.sxy) < 1e-9 * st.sxx);
    }
    // Small-strain c_L = sqrt(1.5 K / rho0) (spec §5).
    CHECK(dem::lattice_wave_speed(law, 7870.0) == Approx(std::sqrt(1.5 * 166e9 / 7870.0)).epsilon(1e-12));
}

TEST_CASE("Option A' reproduces sigma_xx = p(V/V0) in uniaxial strain on real particles", "[dem][bond_law]") {
    // Independent lattice sum: a periodic strip of particles, deformed affinely x -> a x, stress of a middle
    // element from the simulation's virial diagnostics, against Murnaghan p(a).
    const auto m = test::iron_eos();
    for (double angle : {30.0, 0.0}) {
        dem::SimulationParams sp;
        sp.bond_law = test::law_params(BondLawKind::UniaxialTabulated, angle);
        for (double a : {0.97, 0.9, 0.8, 0.7, 0.6}) {
            auto c = test::strip(30, angle == 0.0 ? 4 : 3, angle);
            for (double& x : c.particles.x) x *= a;
            dem::Simulation sim(std::move(c), m, sp);
            const auto d = sim.element_diagnostics();
            const std::size_t mid = test::central_element(sim.particles());
            INFO("angle " << angle << " a " << a);
            // The spline on 4096 intervals reproduces the calibration to ~1e-9; the 0 deg recursion's cubic
            // interpolation adds ~1e-8. 1e-6 relative bounds both.
            CHECK(d.sxx[mid] == Approx(m.parent.pressure_at_ratio(a)).epsilon(1e-6));
            CHECK(d.J[mid] == Approx(a).epsilon(1e-12));
            CHECK(d.pressure[mid] == Approx(m.parent.pressure_at_ratio(a)).epsilon(1e-12));
        }
    }
    // c_L = sqrt(K / rho0) for the uniaxial calibration (sigma_xx = p at small strain means modulus K).
    const auto law = dem::make_bond_law(test::law_params(BondLawKind::UniaxialTabulated), m);
    CHECK(dem::lattice_wave_speed(law, 7870.0) == Approx(std::sqrt(166e9 / 7870.0)).epsilon(1e-8));
}

TEST_CASE("Option A' calibration at 30 deg is the closed form of spec §5", "[dem][bond_law]") {
    const auto eos = test::alpha_eos();
    const auto phi = dem::UniaxialTabulatedBond::calibrate(eos, 30.0, 0.55, 1.5, 950);
    const double ds = 0.95 / 950;
    for (std::size_t k : {0u, 100u, 449u, 700u}) {
        const double s = 0.55 + k * ds;
        // spec §5: F = p(a) A(a) h l / (2 * 3/4 a^2 d0^2), A = (sqrt3/2) d0^2 a; phi = F / (h l0).
        const double a = std::sqrt((s * s - 0.25) / 0.75);
        const double F_over_hd = eos.pressure_at_ratio(a) * (sqrt3 / 2 * a) * s / (2 * 0.75 * a * a);
        CHECK(phi[k] == Approx(F_over_hd).epsilon(1e-12));
    }
}

TEST_CASE("bond law parameters are validated", "[dem][bond_law]") {
    const auto m = test::iron_eos();
    auto p = test::law_params(BondLawKind::UniaxialTabulated, 15.0);
    CHECK_THROWS_AS(dem::make_bond_law(p, m), InputError);
    p.calibration_angle_deg = 90.0;  // = 30 mod 60
    CHECK_NOTHROW(dem::make_bond_law(p, m));
    p.s_min = 0.5;
    CHECK_THROWS_AS(dem::make_bond_law(p, m), InputError);
    CHECK_THROWS_AS(dem::parse_bond_law_kind("morse", "deck.toml:3:1: key 'bond_law.kind'"), InputError);
    CHECK(dem::parse_bond_law_kind("murnaghan_hydrostatic", "x") == BondLawKind::HydrostaticMurnaghan);
}
