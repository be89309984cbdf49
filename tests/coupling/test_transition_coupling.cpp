// The coupling's own numerics: the pure-phase pressure tables p(J) against the Murnaghan closed form, and the
// tabulated transformation enthalpy against thermo::Phase (the kinetics tables are tested in tests/kinetics).
#include "../thermo/iron_data.hpp"
#include "coupling/transition_coupling.hpp"
#include "dem/particles.hpp"
#include "thermo/mixture.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>

using namespace shockdem;

namespace {
// A coupling over one 9 um element (the tables do not depend on the particles).
coupling::TransitionCoupling one_element_coupling(const thermo::TwoPhaseMaterial& mat) {
    dem::Particles p;
    p.resize(1);
    p.radius0[0] = p.radius[0] = 4.5e-6;
    p.mass[0] = 1e-12;
    return coupling::TransitionCoupling(mat, {}, p);
}
} // namespace

TEST_CASE("pure-phase pressure tables match the Murnaghan closed form", "[coupling][tables]") {
    const auto mat = test::table1_iron();
    const coupling::TransitionCoupling c = one_element_coupling(mat);
    const double V0 = mat.parent.eos().V0_m3_kg;
    double worst = 0.0;
    const double lo = coupling::TransitionCoupling::kPressureTableJ[0], hi = coupling::TransitionCoupling::kPressureTableJ[1];
    for (int k = 0; k < 10007; ++k) {  // off the nodes
        const double J = lo + (hi - lo) * k / 10007.0;
        worst = std::max({worst, std::abs(c.pure_phase_pressure(J, 0) - mat.parent.eos().pressure(J * V0)),
                          std::abs(c.pure_phase_pressure(J, 1) - mat.product.eos().pressure(J * V0))});
    }
    INFO("worst |p_table - p_Murnaghan| = " << worst << " Pa");
    // The stated interpolation bound is 0.01 Pa; the closed form's own round-off at ~150 GPa is ~3e-5 Pa. 0.05 Pa is
    // five times the bound and 2e-11 of the deck's 2.6 GPa pressure scale per 1 % of strain.
    CHECK(worst < 0.05);
    // Outside the range: the closed form itself.
    CHECK(c.pure_phase_pressure(0.5, 0) == mat.parent.eos().pressure(0.5 * V0));
    CHECK(c.pure_phase_pressure(1.3, 1) == mat.product.eos().pressure(1.3 * V0));
}

TEST_CASE("tabulated transformation enthalpy matches thermo::Phase", "[coupling][tables]") {
    const auto mat = test::table1_iron();
    const kinetics::ElementModel m(mat, thermo::KineticsOrder::First, 300.0);
    double worst = 0.0;
    for (int k = 0; k <= 2000; ++k) {
        const double pr = -4e9 + 1e8 * k / 2.0;  // -4 .. 96 GPa
        for (const double T : {300.0, 800.0, 2000.0})
            worst = std::max(worst, std::abs(m.enthalpy_of_transformation(pr, T) -
                                             (mat.product.enthalpy(pr, T) - mat.parent.enthalpy(pr, T))));
    }
    INFO("worst enthalpy difference " << worst << " J/kg");
    // Same table as dG (tests/kinetics: <= 2e-8 J/kg, interpolation and round-off of ~1e7 J/kg terms).
    CHECK(worst < 2e-8);
}

TEST_CASE("the mixture Newton with tabulated phase volumes matches the closed-form one", "[coupling][tables]") {
    const auto mat = test::table1_iron();
    const coupling::TransitionCoupling c = one_element_coupling(mat);
    const double V0 = mat.parent.eos().V0_m3_kg;
    double worst = 0.0;
    for (const double lam : {0.01, 0.3, 0.5, 0.9, 0.999})
        for (int k = 0; k <= 200; ++k) {
            const double J = 0.7 + 0.35 * k / 200.0;  // about -4 to 80 GPa
            const auto ref = thermo::mixture_pressure_from(mat.parent.eos(), mat.product.eos(), J * V0, lam, 0.0);
            REQUIRE(ref.converged);
            worst = std::max(worst, std::abs(c.mixed_phase_pressure(J, lam) - ref.p_Pa));
        }
    INFO("worst |p_table - p_closed| = " << worst << " Pa");
    // The tables move the root by ~3e-4 Pa (transition_coupling.cpp); Newton stops within ~0.04 Pa of its own root
    // (thermo/mixture.hpp), and the two runs may stop after different iterations: 0.1 Pa bounds both.
    CHECK(worst < 0.1);
}
