#pragma once
// Quantities with units, as written in material files, decks and CLI options.
//
// Internally shockdem is SI throughout (Pa, m^3/kg, J/kg, J/(kg K), K, m, s). Every dimensional number a
// user writes carries its unit ("166 GPa", "0.4414 J/(g*K)"); parse_quantity() checks that the unit has the
// dimension the key expects and converts to SI, so "166 J/g" for a bulk modulus is an error, not a number.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shockdem::units {

enum class Dimension {
    Dimensionless,
    Pressure,              // Pa
    Density,               // kg/m^3
    SpecificVolume,        // m^3/kg
    SpecificEnergy,        // J/kg
    SpecificHeat,          // J/(kg K), also specific entropy
    Temperature,           // K
    Velocity,              // m/s
    Length,                // m
    Time,                  // s
    ThermalConductivity,   // W/(m K)
    SpecificPower,         // W/kg
};

// "pressure", "density", ... for messages.
std::string_view dimension_name(Dimension d);
// Unit spellings accepted for a dimension, for messages ("GPa, MPa, Pa, ...").
std::string accepted_units(Dimension d);

// Factor that converts a value in `unit` to SI, if `unit` is a known spelling of dimension `d`.
std::optional<double> si_factor(std::string_view unit, Dimension d);

// Parse "<number> <unit>" (spaces optional) into SI. Throws InputError whose message starts with `where`
// (e.g. "materials/iron.toml:12:1: key 'phase.alpha.bulk_modulus'") and says what is wrong.
double parse_quantity(std::string_view text, Dimension d, std::string_view where);

// Common SI conversions used in code and tests (documented constants, not magic numbers).
inline constexpr double GPa = 1.0e9;          // Pa
inline constexpr double J_per_g = 1.0e3;      // J/kg
inline constexpr double J_per_gK = 1.0e3;     // J/(kg K)
inline constexpr double g_per_cm3 = 1.0e3;    // kg/m^3
inline constexpr double cm3_per_g = 1.0e-3;   // m^3/kg
inline constexpr double km_per_s = 1.0e3;     // m/s
inline constexpr double um = 1.0e-6;          // m
inline constexpr double ns = 1.0e-9;          // s

} // namespace shockdem::units
