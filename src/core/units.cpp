#include "core/units.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::units {
namespace {

struct UnitSpelling {
    std::string_view symbol;
    Dimension dim;
    double to_si;
};

// Spellings are compared after removing blanks; '^' before an exponent is optional ("cm3" == "cm^3").
constexpr std::array kUnits{
    UnitSpelling{"Pa", Dimension::Pressure, 1.0},
    UnitSpelling{"kPa", Dimension::Pressure, 1.0e3},
    UnitSpelling{"MPa", Dimension::Pressure, 1.0e6},
    UnitSpelling{"GPa", Dimension::Pressure, 1.0e9},
    UnitSpelling{"bar", Dimension::Pressure, 1.0e5},
    UnitSpelling{"kbar", Dimension::Pressure, 1.0e8},
    UnitSpelling{"Mbar", Dimension::Pressure, 1.0e11},
    UnitSpelling{"kg/m3", Dimension::Density, 1.0},
    UnitSpelling{"g/cm3", Dimension::Density, 1.0e3},
    UnitSpelling{"g/cc", Dimension::Density, 1.0e3},
    UnitSpelling{"m3/kg", Dimension::SpecificVolume, 1.0},
    UnitSpelling{"cm3/g", Dimension::SpecificVolume, 1.0e-3},
    UnitSpelling{"J/kg", Dimension::SpecificEnergy, 1.0},
    UnitSpelling{"kJ/kg", Dimension::SpecificEnergy, 1.0e3},
    UnitSpelling{"J/g", Dimension::SpecificEnergy, 1.0e3},
    UnitSpelling{"kJ/g", Dimension::SpecificEnergy, 1.0e6},
    UnitSpelling{"J/(kg*K)", Dimension::SpecificHeat, 1.0},
    UnitSpelling{"J/kg/K", Dimension::SpecificHeat, 1.0},
    UnitSpelling{"J/(g*K)", Dimension::SpecificHeat, 1.0e3},
    UnitSpelling{"J/g/K", Dimension::SpecificHeat, 1.0e3},
    UnitSpelling{"kJ/(kg*K)", Dimension::SpecificHeat, 1.0e3},
    UnitSpelling{"kJ/kg/K", Dimension::SpecificHeat, 1.0e3},
    UnitSpelling{"K", Dimension::Temperature, 1.0},
    UnitSpelling{"m/s", Dimension::Velocity, 1.0},
    UnitSpelling{"km/s", Dimension::Velocity, 1.0e3},
    UnitSpelling{"mm/us", Dimension::Velocity, 1.0e3},
    UnitSpelling{"um/ns", Dimension::Velocity, 1.0e3},
    UnitSpelling{"m", Dimension::Length, 1.0},
    UnitSpelling{"cm", Dimension::Length, 1.0e-2},
    UnitSpelling{"mm", Dimension::Length, 1.0e-3},
    UnitSpelling{"um", Dimension::Length, 1.0e-6},
    UnitSpelling{"µm", Dimension::Length, 1.0e-6},
    UnitSpelling{"nm", Dimension::Length, 1.0e-9},
    UnitSpelling{"s", Dimension::Time, 1.0},
    UnitSpelling{"ms", Dimension::Time, 1.0e-3},
    UnitSpelling{"us", Dimension::Time, 1.0e-6},
    UnitSpelling{"µs", Dimension::Time, 1.0e-6},
    UnitSpelling{"ns", Dimension::Time, 1.0e-9},
    UnitSpelling{"ps", Dimension::Time, 1.0e-12},
    UnitSpelling{"W/(m*K)", Dimension::ThermalConductivity, 1.0},
    UnitSpelling{"W/m/K", Dimension::ThermalConductivity, 1.0},
    UnitSpelling{"W/kg", Dimension::SpecificPower, 1.0},
};

std::string normalise(std::string_view unit) {
    std::string out;
    for (char c : unit) {
        if (std::isspace(static_cast<unsigned char>(c)) || c == '^') continue;
        out += (c == '.') ? '*' : c; // "J/(g.K)" == "J/(g*K)"
    }
    return out;
}

} // namespace

std::string_view dimension_name(Dimension d) {
    switch (d) {
    case Dimension::Dimensionless: return "dimensionless number";
    case Dimension::Pressure: return "pressure";
    case Dimension::Density: return "density";
    case Dimension::SpecificVolume: return "specific volume";
    case Dimension::SpecificEnergy: return "specific energy";
    case Dimension::SpecificHeat: return "specific heat (or entropy)";
    case Dimension::Temperature: return "temperature";
    case Dimension::Velocity: return "velocity";
    case Dimension::Length: return "length";
    case Dimension::Time: return "time";
    case Dimension::ThermalConductivity: return "thermal conductivity";
    case Dimension::SpecificPower: return "power per mass";
    }
    return "?";
}

std::string accepted_units(Dimension d) {
    std::string out;
    for (const auto& u : kUnits) {
        if (u.dim != d) continue;
        if (!out.empty()) out += ", ";
        out += u.symbol;
    }
    return out.empty() ? std::string("no unit") : out;
}

std::optional<double> si_factor(std::string_view unit, Dimension d) {
    const std::string n = normalise(unit);
    for (const auto& u : kUnits)
        if (u.dim == d && normalise(u.symbol) == n) return u.to_si;
    return std::nullopt;
}

double parse_quantity(std::string_view text, Dimension d, std::string_view where) {
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string_view::npos)
        throw InputError(fmt::format("{}: empty value, expected a {}{}", where, dimension_name(d),
                                     d == Dimension::Dimensionless ? "" : " with a unit (" + accepted_units(d) + ")"));
    text.remove_prefix(first);
    double value = 0.0;
    const char* begin = text.data();
    const char* end = text.data() + text.size();
    // from_chars rejects a leading '+', which users write; skip it.
    if (*begin == '+') ++begin;
    const auto [ptr, ec] = std::from_chars(begin, end, value);
    if (ec != std::errc() || !std::isfinite(value))
        throw InputError(fmt::format("{}: '{}' does not start with a finite number", where, text));
    std::string_view unit(ptr, static_cast<std::size_t>(end - ptr));
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.front()))) unit.remove_prefix(1);
    while (!unit.empty() && std::isspace(static_cast<unsigned char>(unit.back()))) unit.remove_suffix(1);
    const std::string n = normalise(unit);
    if (d == Dimension::Dimensionless) {
        if (!n.empty())
            throw InputError(fmt::format("{}: '{}' should be a plain number without a unit", where, text));
        return value;
    }
    if (n.empty())
        throw InputError(fmt::format("{}: '{}' has no unit; a {} needs one of: {}", where, text, dimension_name(d),
                                     accepted_units(d)));
    if (const auto f = si_factor(n, d)) {
        // A value that overflows (or underflows to zero or a subnormal) in SI is not the number the user wrote.
        const double si = value * *f;
        if (!std::isfinite(si) || (value != 0.0 && !std::isnormal(si)))
            throw InputError(fmt::format("{}: '{}' is not representable in SI units ({:g} {} = {:g})", where, text, value,
                                         unit, si));
        return si;
    }
    // Name the dimension the unit does have, if any: "J/g is a specific energy, not a pressure".
    for (const auto& u : kUnits)
        if (normalise(u.symbol) == n)
            throw InputError(fmt::format("{}: unit '{}' is a {}, but a {} is expected ({})", where, unit,
                                         dimension_name(u.dim), dimension_name(d), accepted_units(d)));
    throw InputError(fmt::format("{}: unknown unit '{}' for a {} (use one of: {})", where, unit, dimension_name(d),
                                 accepted_units(d)));
}

} // namespace shockdem::units
