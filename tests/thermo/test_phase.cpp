#include "iron_data.hpp"
#include "thermo/phase.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace shockdem;

TEST_CASE("at p = 0 and T = T0 H, S, G are the reference values", "[thermo][phase]") {
    const thermo::Phase a(test::alpha_data(), 300.0);
    CHECK(a.enthalpy(0.0, 300.0) == Approx(79.3e3).epsilon(1e-15));
    CHECK(a.entropy(0.0, 300.0) == Approx(489.0).epsilon(1e-15));
    CHECK(a.gibbs(0.0, 300.0) == Approx(79.3e3 - 300.0 * 489.0).epsilon(1e-14));
    CHECK(a.isentrope_temperature(0.0) == 300.0);
}

TEST_CASE("at T = T0 the gamma0 terms cancel in G", "[thermo][phase]") {
    // Closed form at T = T0: G = H0 - T0 S0 + beta V0 B0/(beta - 1) [x^(1-1/beta) - 1], independent of gamma0 and cv.
    auto d = test::alpha_data();
    const thermo::Phase a(d, 300.0);
    const double p = 12e9, B0 = d.KT_Pa / d.beta, V0 = 1.0 / d.rho0_kg_m3, x = p / B0 + 1.0;
    const double closed = d.H0_J_kg - 300.0 * d.S0_J_kgK + d.beta * V0 * B0 / (d.beta - 1.0) * (std::pow(x, 1.0 - 1.0 / d.beta) - 1.0);
    CHECK(a.gibbs(p, 300.0) == Approx(closed).epsilon(1e-13));
    d.gamma0 = 0.3;  // changing gamma0 must not change G at T0
    CHECK(thermo::Phase(d, 300.0).gibbs(p, 300.0) == Approx(closed).epsilon(1e-13));
}

TEST_CASE("H, S at p = 0 follow cv: H - H0 = cv (T - T0), S - S0 = cv ln(T/T0)", "[thermo][phase]") {
    const thermo::Phase e(test::epsilon_data(), 300.0);
    CHECK(e.enthalpy(0.0, 700.0) - 169e3 == Approx(446.0 * 400.0).epsilon(1e-13));
    CHECK(e.entropy(0.0, 700.0) - 539.0 == Approx(446.0 * std::log(700.0 / 300.0)).epsilon(1e-13));
}

TEST_CASE("dG/dT = -S and dG/dp = gibbs_volume", "[thermo][phase]") {
    const thermo::Phase a(test::alpha_data(), 300.0);
    const double p = 15e9, T = 650.0;
    // Central differences: relative truncation ~1e-9 at these steps; 1e-6 is a safe bound.
    CHECK((a.gibbs(p, T + 0.01) - a.gibbs(p, T - 0.01)) / 0.02 == Approx(-a.entropy(p, T)).epsilon(1e-6));
    CHECK((a.gibbs(p + 1e6, T) - a.gibbs(p - 1e6, T)) / 2e6 == Approx(a.gibbs_volume(p, T)).epsilon(1e-6));
    CHECK(a.gibbs_volume(p, 300.0) == Approx(a.volume(p)).epsilon(1e-15));
}

TEST_CASE("isentrope temperature matches Eq. 3 by hand", "[thermo][phase]") {
    // alpha at 13 GPa: x = 13/39.0588 + 1 = 1.332831, x^(1/4.25) = exp(0.287305/4.25) = 1.069938,
    // T = 300 exp(1.68 * 0.069938) = 337.403 K (hand arithmetic to 6 digits, hence the 2 mK margin).
    const thermo::Phase a(test::alpha_data(), 300.0);
    CHECK(a.isentrope_temperature(13e9) == Approx(337.403).margin(2e-3));
}
