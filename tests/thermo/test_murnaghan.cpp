#include "thermo/murnaghan.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using shockdem::thermo::MurnaghanEos;

TEST_CASE("Murnaghan p(V) and V(p) are inverse and match hand values", "[thermo][murnaghan]") {
    // alpha iron: B0 = 166/4.25 = 39.0588 GPa, V0 = 1/7870 m^3/kg.
    const auto e = MurnaghanEos::from_bulk_modulus(7870.0, 166e9, 4.25);
    CHECK(e.B0_Pa == Approx(166e9 / 4.25).epsilon(1e-15));
    // V/V0 = 0.9: p = B0 (0.9^-4.25 - 1); by hand 0.9^-4.25 = exp(4.25 * 0.1053605) = 1.564838, p = 39.0588 * 0.564838.
    CHECK(e.pressure_at_ratio(0.9) == Approx(166e9 / 4.25 * (std::exp(4.25 * -std::log(0.9)) - 1.0)).epsilon(1e-14));
    CHECK(e.pressure_at_ratio(0.9) / 1e9 == Approx(22.0619).margin(1e-4));
    for (double p : {-20e9, 0.0, 13e9, 100e9}) CHECK(e.pressure(e.volume(p)) == Approx(p).margin(1e-3));
    CHECK(e.volume(0.0) == Approx(1.0 / 7870.0).epsilon(1e-15));
}

TEST_CASE("Murnaghan bulk modulus is K_T + beta p and dV/dp = -V/K", "[thermo][murnaghan]") {
    const auto e = MurnaghanEos::from_bulk_modulus(8280.0, 139.6e9, 4.4);
    const double p = 20e9, h = 1e6;
    CHECK(e.bulk_modulus(p) == Approx(139.6e9 + 4.4 * p).epsilon(1e-14));
    // Central difference error ~ h^2 V''' ~ 1e-12 relative; 1e-8 is generous.
    CHECK(e.dvolume_dpressure(p) == Approx((e.volume(p + h) - e.volume(p - h)) / (2 * h)).epsilon(1e-8));
}
