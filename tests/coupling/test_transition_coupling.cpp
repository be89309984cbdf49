// The coupling's own numerics: the pure-phase pressure tables p(J) against the cold curves (Murnaghan and Vinet), and the
// tabulated transformation enthalpy against thermo::Phase (the kinetics tables are tested in tests/kinetics).
#include "../thermo/iron_data.hpp"
#include "coupling/transition_coupling.hpp"
#include "dem/particles.hpp"
#include "thermo/mixture.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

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

namespace {
// The tables' material cases, one shared test body each (OpenMM style): the study's Murnaghan iron, and the same
// alpha with the Vinet epsilon of materials/iron_modern.toml (Dewaele et al. 2006, typed here: rho0 8269.378 kg/m^3,
// K0 163.4 GPa, K0' 5.38; a Vinet phase has the Mie-Grueneisen free energy). H0 stays Table 1's: the tables do not
// read it.
struct TableCase {
    const char* name;
    thermo::TwoPhaseMaterial material;
};
std::vector<TableCase> table_cases() {
    auto vinet = test::table1_iron();
    const thermo::PhaseThermal mg{thermo::ThermalModel::MieGruneisen, -1.0};
    thermo::PhaseData eps = test::epsilon_data();
    eps.rho0_kg_m3 = 8269.378;
    eps.KT_Pa = 163.4e9;
    eps.beta = 5.38;
    eps.eos_form = thermo::ColdCurveForm::Vinet;
    vinet.parent = thermo::Phase(test::alpha_data(), 300.0, mg);
    vinet.product = thermo::Phase(eps, 300.0, mg);
    return {{"Murnaghan alpha + Murnaghan epsilon (Table 1)", test::table1_iron()},
            {"Murnaghan alpha + Vinet epsilon (iron_modern)", vinet}};
}

// The shared test body: body(case name, coupling, parent curve, product curve), one SECTION per case.
template <class Body>
void for_each_table_case(Body&& body) {
    for (const TableCase& tc : table_cases()) {
        SECTION(tc.name) {
            const coupling::TransitionCoupling c = one_element_coupling(tc.material);
            body(tc.name, c, tc.material.parent.cold(), tc.material.product.cold());
        }
    }
}
} // namespace

TEST_CASE("pure-phase pressure tables match the cold curves", "[coupling][tables]") {
    for_each_table_case([](const char* name, const coupling::TransitionCoupling& c, const thermo::ColdCurve& pa,
                           const thermo::ColdCurve& pe) {
        const double V0 = pa.V0_m3_kg;
        double worst = 0.0;
        const double lo = coupling::TransitionCoupling::kPressureTableJ[0], hi = coupling::TransitionCoupling::kPressureTableJ[1];
        for (int k = 0; k < 10007; ++k) {  // off the nodes
            const double J = lo + (hi - lo) * k / 10007.0;
            worst = std::max({worst, std::abs(c.pure_phase_pressure(J, 0) - pa.pressure(J * V0)),
                              std::abs(c.pure_phase_pressure(J, 1) - pe.pressure(J * V0))});
        }
        INFO(name << ": worst |p_table - p_cold| = " << worst << " Pa");
        // The stated interpolation bound is 0.01 Pa (both forms); the closed form's own round-off at ~150 GPa is
        // ~3e-5 Pa. 0.05 Pa is five times the bound and 2e-11 of the deck's 2.6 GPa pressure scale per 1 % of
        // strain; a wrong derivative at the nodes (dp/dJ = -K/J) would show as ~1e4 Pa.
        CHECK(worst < 0.05);
        // Outside the range: the cold curve itself.
        CHECK(c.pure_phase_pressure(0.5, 0) == pa.pressure(0.5 * V0));
        CHECK(c.pure_phase_pressure(1.3, 1) == pe.pressure(1.3 * V0));
    });
}

TEST_CASE("the mixture Newton with tabulated phase volumes matches the untabulated one", "[coupling][tables]") {
    for_each_table_case([](const char* name, const coupling::TransitionCoupling& c, const thermo::ColdCurve& pa,
                           const thermo::ColdCurve& pe) {
        const double V0 = pa.V0_m3_kg;
        double worst = 0.0;
        for (const double lam : {0.01, 0.3, 0.5, 0.9, 0.999})
            for (int k = 0; k <= 200; ++k) {
                const double J = 0.7 + 0.35 * k / 200.0;  // about -4 to 80 GPa
                // Reference: the same Newton on each phase's own V(p) (Murnaghan closed form, Vinet by Brent).
                const auto ref = thermo::mixture_pressure_from(pa, pe, J * V0, lam, 0.0);
                REQUIRE(ref.converged);
                worst = std::max(worst, std::abs(c.mixed_phase_pressure(J, lam) - ref.p_Pa));
            }
        INFO(name << ": worst |p_table - p_untabulated| = " << worst << " Pa");
        // The tables move the root by ~3e-4 Pa (transition_coupling.cpp; Vinet's Brent nodes add ~1e-15 relative
        // in V, the same order); Newton stops within ~0.04 Pa of its own root (thermo/mixture.hpp), and the two
        // runs may stop after different iterations: 0.1 Pa bounds both.
        CHECK(worst < 0.1);
    });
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

namespace {
// Table 1's iron with the Mie-Grueneisen free energy (q = -1) and thresholds out of reach, so one element stays alpha.
thermo::TwoPhaseMaterial mg_alpha_only() {
    auto m = test::table1_iron_mie_gruneisen();
    m.thresholds = {1e9, -1e9};
    return m;
}
// Drives one element through a J history with a heating power [W]; returns the element after the last step.
struct OneElement {
    dem::Particles p;
    std::unique_ptr<coupling::TransitionCoupling> c;
    dem::Box box;
    dem::BondList bonds;
    dem::ContactList contacts;
    std::int64_t step = 0;
    explicit OneElement(const thermo::TwoPhaseMaterial& mat) {
        p.resize(1);
        p.radius0[0] = p.radius[0] = 4.5e-6;
        p.mass[0] = 1e-12;
        c = std::make_unique<coupling::TransitionCoupling>(mat, coupling::TransitionParams{}, p);
        c->initialise(p);
    }
    double J_prev = 1.0;
    // The stepper's thermal work over the drift (dem::StepContext::thermal_work): p_th V0 (J - J_prev), V0 = m / rho0.
    void advance(double J, double heating_W, double dt = 1e-10) {
        const double V0 = p.mass[0] / c->engine().model().material().parent.data().rho0_kg_m3;
        const std::vector<double> Jv{J}, q{heating_W}, w{p.thermal_pressure[0] * V0 * (J - J_prev)};
        const dem::StepContext ctx{step * dt, dt, step, box, bonds, contacts, Jv, q, w};
        c->advance(ctx, p);
        J_prev = J;
        ++step;
    }
};
} // namespace

TEST_CASE("Mie-Grueneisen coupling: heating at fixed V raises T and p, expansion cools along the adiabat", "[coupling][mie_gruneisen]") {
    const auto mat = mg_alpha_only();
    const auto mg = mat.parent.mie_gruneisen();
    OneElement e(mat);
    const double V0 = mg.cold.V0_m3_kg, m = e.p.mass[0];
    // Compress to J = 0.85 without heat: on the isentrope (p = p_c, T = T_r, no thermal pressure).
    for (int k = 1; k <= 50; ++k) e.advance(1.0 - 0.15 * k / 50.0, 0.0);
    CHECK(e.p.temperature[0] == Approx(thermo::mg_isentrope_temperature(mg, 0.85 * V0)).epsilon(1e-12));
    CHECK(e.p.pressure[0] == Approx(mg.cold.pressure(0.85 * V0)).epsilon(1e-12));
    CHECK(e.p.thermal_pressure[0] == Approx(0.0).margin(1e-3));
    // Heat at fixed V: 100 steps of 1e-10 s at 44.14 W into 1e-12 kg of c_v 441.4 (10 K a step): dT = 1000 K exactly, no work.
    for (int k = 0; k < 100; ++k) e.advance(0.85, 44.14);
    const double dT = 1000.0;
    CHECK(e.p.temperature[0] == Approx(thermo::mg_isentrope_temperature(mg, 0.85 * V0) + dT).epsilon(1e-10));
    const double pth = thermo::mg_thermal_pressure(mg, 0.85 * V0, dT);
    CHECK(e.p.thermal_pressure[0] == Approx(pth).epsilon(1e-9));
    CHECK(e.p.pressure[0] == Approx(mg.cold.pressure(0.85 * V0) + pth).epsilon(1e-10));
    CHECK(e.c->ledger().thermal_work_J == Approx(0.0).margin(1e-25));
    // Expand adiabatically to J = 0.95 in N steps: the entropy S0 + c_v ln(T / T_r(V)) stays, to O(1/N) (the thermal
    // work is booked with p_th of each step's start: first order in the step). N = 200 and 400: the error halves.
    const auto S = [&](const dem::Particles& p, double J) {
        return std::log(p.temperature[0] / thermo::mg_isentrope_temperature(mg, J * V0));
    };
    const double S1 = S(e.p, 0.85);
    double err_prev = 0.0;
    for (int N : {200, 400}) {
        OneElement f(mat);
        for (int k = 1; k <= 50; ++k) f.advance(1.0 - 0.15 * k / 50.0, 0.0);
        for (int k = 0; k < 100; ++k) f.advance(0.85, 44.14);
        const double work0 = f.c->ledger().thermal_work_J;
        for (int k = 1; k <= N; ++k) f.advance(0.85 + 0.10 * k / N, 0.0);
        const double err = std::abs(S(f.p, 0.95) - S1);
        INFO("N " << N << ": ln(T/T_r) change " << err);
        CHECK(err < 2e-3 * 200.0 / N);  // first-order: ~1e-3 of ln(T/T_r) ~ 0.9 at N = 200
        if (err_prev > 0.0) CHECK(err / err_prev == Approx(0.5).margin(0.05));
        err_prev = err;
        // The thermal work booked equals the thermal energy the element lost: m c_v (dT_before - dT_after).
        const double dT_after = f.p.temperature[0] - thermo::mg_isentrope_temperature(mg, 0.95 * V0);
        CHECK(f.c->ledger().thermal_work_J - work0 == Approx(m * mg.cv_J_kgK * (dT - dT_after)).epsilon(1e-9));
    }
}

TEST_CASE("an element that completes its transformation at a fixed J takes the product's pressure, not its last mixture's",
          "[coupling][cache]") {
    // The coupling keeps a pure element's pressure while its J is unchanged to the bit; the mixture pressure it held
    // before completing (lambda just below 1) must not be kept. Both the cold model and the Mie-Grueneisen one.
    for (const bool mg : {false, true}) {
        CAPTURE(mg);
        OneElement e(mg ? test::table1_iron_mie_gruneisen() : test::table1_iron());
        // One step to J = 0.85 (~27 GPa): the element starts it pure (its pressure cached at this J) and leaves it
        // moving forward; it then completes at the same J.
        e.advance(0.85, 0.0);
        int steps = 0;
        while (e.p.lambda[0] < 1.0 && steps < 20000) {
            e.advance(0.85, 0.0);
            ++steps;
        }
        REQUIRE(e.p.lambda[0] == 1.0);  // completed (within first-order completion of 1, then set there)
        e.advance(0.85, 0.0);           // the same J to the bit, now a pure product
        if (mg) {
            const auto& prod = e.c->engine().model().mie_gruneisen_product();
            const double Vm = 0.85 * e.c->engine().model().mie_gruneisen_parent().cold.V0_m3_kg;
            const double dT = e.p.temperature[0] - thermo::mg_isentrope_temperature(prod, Vm);
            // p = p_c(V) + (Gamma / V) c_v dT_irr of the product: to the round-off of dT recovered from T
            CHECK(e.p.pressure[0] == Approx(prod.cold.pressure(Vm) + thermo::mg_thermal_pressure(prod, Vm, dT)).epsilon(1e-12));
        } else {
            CHECK(e.p.pressure[0] == e.c->pure_phase_pressure(0.85, 1));  // the product's table value, to the bit
        }
    }
}
