#include "iron_data.hpp"
#include "thermo/mixture.hpp"

#include <catch2/catch.hpp>

using namespace shockdem;

TEST_CASE("mixture pressure inverts the mixture volume", "[thermo][mixture]") {
    const auto m = test::table1_iron();
    const auto& a = m.parent.eos();
    const auto& e = m.product.eos();
    for (double lambda : {0.0, 1e-3, 0.25, 0.5, 0.9, 1.0})
        for (double p : {-15e9, 0.0, 5e9, 13e9, 40e9, 200e9}) {
            const double V = thermo::mixture_volume(a, e, p, lambda);
            const auto r = thermo::mixture_pressure(a, e, V, lambda);
            REQUIRE(r.converged);
            // Newton stops at a step below 1e-14 * B0 ~ 4e-4 Pa; allow 1 Pa plus 1e-12 relative.
            CHECK(r.p_Pa == Approx(p).margin(1.0).epsilon(1e-12));
            CHECK(r.iterations <= 8);
        }
}

TEST_CASE("pure phases reduce to the Murnaghan inverse", "[thermo][mixture]") {
    const auto m = test::table1_iron();
    const double V = 0.9 / 7870.0;
    CHECK(thermo::mixture_pressure(m.parent.eos(), m.product.eos(), V, 0.0).p_Pa == Approx(m.parent.eos().pressure(V)));
    CHECK(thermo::mixture_pressure(m.parent.eos(), m.product.eos(), V, 1.0).p_Pa == Approx(m.product.eos().pressure(V)));
}

TEST_CASE("invalid mixture inputs are reported, not NaN", "[thermo][mixture]") {
    const auto m = test::table1_iron();
    CHECK_FALSE(thermo::mixture_pressure(m.parent.eos(), m.product.eos(), -1.0, 0.5).converged);
    CHECK_FALSE(thermo::mixture_pressure(m.parent.eos(), m.product.eos(), 1e-4, 1.5).converged);
}

TEST_CASE("warm start from a nearby pressure converges to the same root", "[thermo][mixture]") {
    const auto m = test::table1_iron();
    const auto& a = m.parent.eos();
    const auto& e = m.product.eos();
    const double V = thermo::mixture_volume(a, e, 14e9, 0.3);
    for (double start : {14.005e9, 13e9, 0.0, -25e9, -1e12}) {  // the last is outside the domain: restarts inside
        const auto r = thermo::mixture_pressure_from(a, e, V, 0.3, start);
        REQUIRE(r.converged);
        CHECK(r.p_Pa == Approx(14e9).margin(1.0));
    }
    CHECK(thermo::mixture_pressure_from(a, e, V, 0.3, 14.005e9).iterations <= 2);
}
