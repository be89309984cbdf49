#include "core/error.hpp"
#include "core/units.hpp"

#include <catch2/catch.hpp>

using namespace shockdem;
using units::Dimension;

TEST_CASE("quantities convert to SI by their unit", "[units]") {
    // Exact decimal factors: GPa = 1e9 Pa, J/g = 1e3 J/kg, g/cm^3 = 1e3 kg/m^3.
    CHECK(units::parse_quantity("166 GPa", Dimension::Pressure, "t") == Approx(166e9).epsilon(1e-15));
    CHECK(units::parse_quantity("13.40 J/g", Dimension::SpecificEnergy, "t") == Approx(13400.0).epsilon(1e-15));
    CHECK(units::parse_quantity("-8.24J/g", Dimension::SpecificEnergy, "t") == Approx(-8240.0).epsilon(1e-15));
    CHECK(units::parse_quantity("7.87 g/cm^3", Dimension::Density, "t") == Approx(7870.0).epsilon(1e-15));
    CHECK(units::parse_quantity("7.87 g/cm3", Dimension::Density, "t") == Approx(7870.0).epsilon(1e-15));
    CHECK(units::parse_quantity("0.4414 J/(g*K)", Dimension::SpecificHeat, "t") == Approx(441.4).epsilon(1e-15));
    CHECK(units::parse_quantity("0.4414 J/g/K", Dimension::SpecificHeat, "t") == Approx(441.4).epsilon(1e-15));
    CHECK(units::parse_quantity("1 km/s", Dimension::Velocity, "t") == Approx(1000.0));
    CHECK(units::parse_quantity("9 um", Dimension::Length, "t") == Approx(9e-6));
    CHECK(units::parse_quantity("+300 K", Dimension::Temperature, "t") == 300.0);
    CHECK(units::parse_quantity("4.25", Dimension::Dimensionless, "t") == 4.25);
}

TEST_CASE("a unit of the wrong dimension is an error naming both dimensions", "[units]") {
    try {
        units::parse_quantity("166 J/g", Dimension::Pressure, "iron.toml:12:1: key 'phase.alpha.bulk_modulus_KT'");
        FAIL("no error");
    } catch (const InputError& e) {
        const std::string msg = e.what();
        CHECK_THAT(msg, Catch::Contains("iron.toml:12:1"));
        CHECK_THAT(msg, Catch::Contains("specific energy"));
        CHECK_THAT(msg, Catch::Contains("unit 'J/g' is a specific energy, but a pressure is expected"));
    }
}

TEST_CASE("missing, unknown and superfluous units are errors", "[units]") {
    CHECK_THROWS_AS(units::parse_quantity("166", Dimension::Pressure, "t"), InputError);
    CHECK_THROWS_AS(units::parse_quantity("166 Gpa", Dimension::Pressure, "t"), InputError);
    CHECK_THROWS_AS(units::parse_quantity("4.25 GPa", Dimension::Dimensionless, "t"), InputError);
    CHECK_THROWS_AS(units::parse_quantity("abc GPa", Dimension::Pressure, "t"), InputError);
    CHECK_THROWS_AS(units::parse_quantity("", Dimension::Pressure, "t"), InputError);
    CHECK_THROWS_AS(units::parse_quantity("nan GPa", Dimension::Pressure, "t"), InputError);
}
