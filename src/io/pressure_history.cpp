#include "io/pressure_history.hpp"

#include "core/error.hpp"
#include "core/units.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <sstream>

namespace shockdem::io {
namespace {

using units::Dimension;

std::string_view trim(std::string_view s) {
    const auto a = s.find_first_not_of(" \t\r\n");
    if (a == std::string_view::npos) return {};
    const auto b = s.find_last_not_of(" \t\r\n");
    return s.substr(a, b - a + 1);
}

std::vector<std::string_view> split(std::string_view s, char sep) {
    std::vector<std::string_view> out;
    std::size_t start = 0;
    for (;;) {
        const auto at = s.find(sep, start);
        out.push_back(s.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
        if (at == std::string_view::npos) return out;
        start = at + 1;
    }
}

// The whole of `s` as a finite number, or nullopt.
std::optional<double> plain_number(std::string_view s) {
    s = trim(s);
    if (!s.empty() && s.front() == '+') s.remove_prefix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

// A bare number in `bare_unit_si`, or a number with a unit of dimension d.
double value_with_default_unit(std::string_view s, Dimension d, double bare_unit_si, const std::string& where) {
    if (auto v = plain_number(s)) return *v * bare_unit_si;
    return units::parse_quantity(trim(s), d, where);
}

void validate(const PressureHistory& h, const std::string& where) {
    if (h.t_s.empty()) throw InputError(fmt::format("{}: empty pressure history (give at least two t:p points)", where));
    if (h.t_s.size() < 2)
        throw InputError(fmt::format("{}: a pressure history needs at least two points (got one)", where));
    for (std::size_t k = 1; k < h.t_s.size(); ++k)
        if (!(h.t_s[k] > h.t_s[k - 1]))
            throw InputError(fmt::format("{}: non-monotone time: point {} at t = {:g} ns does not come after point {} at "
                                         "t = {:g} ns",
                                         where, k + 1, h.t_s[k] * 1e9, k, h.t_s[k - 1] * 1e9));
}

// Unit of a CSV header cell: "t [ns]", "t (ns)", "t_ns", "time/ns". Empty if none is written.
std::string header_unit(std::string_view cell) {
    cell = trim(cell);
    if (cell.size() >= 2 && cell.front() == '"' && cell.back() == '"') cell = trim(cell.substr(1, cell.size() - 2));
    for (auto [open, close] : {std::pair{'[', ']'}, std::pair{'(', ')'}}) {
        const auto a = cell.find(open);
        const auto b = cell.rfind(close);
        if (a != std::string_view::npos && b != std::string_view::npos && b > a)
            return std::string(trim(cell.substr(a + 1, b - a - 1)));
    }
    for (char sep : {'_', '/'}) {
        const auto at = cell.find(sep);
        if (at != std::string_view::npos) return std::string(trim(cell.substr(at + 1)));
    }
    return {};
}

} // namespace

PressureHistory parse_pressure_history_inline(std::string_view spec, std::string_view where_sv) {
    const std::string where(where_sv);
    PressureHistory h;
    h.source = std::string(spec);
    if (trim(spec).empty()) throw InputError(fmt::format("{}: empty pressure history (give at least two t:p points)", where));
    const auto items = split(spec, ',');
    for (std::size_t k = 0; k < items.size(); ++k) {
        const auto item = trim(items[k]);
        if (item.empty()) throw InputError(fmt::format("{}: point {} is empty (expected t_ns:p_GPa)", where, k + 1));
        const auto parts = split(item, ':');
        if (parts.size() != 2)
            throw InputError(fmt::format("{}: point {} '{}' is not of the form t:p (t in ns, p in GPa, or with units)",
                                         where, k + 1, item));
        h.t_s.push_back(value_with_default_unit(parts[0], Dimension::Time, units::ns, fmt::format("{}: point {} time", where, k + 1)));
        h.p_Pa.push_back(value_with_default_unit(parts[1], Dimension::Pressure, units::GPa,
                                                 fmt::format("{}: point {} pressure", where, k + 1)));
    }
    validate(h, where);
    return h;
}

PressureHistory parse_pressure_history_csv(std::string_view text, const std::string& name) {
    PressureHistory h;
    h.source = name;
    int line_no = 0;
    bool have_header = false;
    int t_col = -1;
    double t_factor = 0.0, p_factor = 0.0;
    std::istringstream in{std::string(text)};
    std::string line;
    while (std::getline(in, line)) {
        ++line_no;
        const auto s = trim(line);
        if (s.empty() || s.front() == '#') continue;
        const auto cells = split(s, ',');
        const std::string where = fmt::format("{}:{}", name, line_no);
        if (cells.size() != 2)
            throw InputError(fmt::format("{}: expected 2 columns (time, pressure), found {}", where, cells.size()));
        if (!have_header) {
            for (int c = 0; c < 2; ++c) {
                const std::string unit = header_unit(cells[static_cast<std::size_t>(c)]);
                if (unit.empty())
                    throw InputError(fmt::format("{}: missing units: header column '{}' names no unit (write e.g. "
                                                 "t_ns,p_GPa or \"t [ns]\",\"p [GPa]\")",
                                                 where, trim(cells[static_cast<std::size_t>(c)])));
                if (auto f = units::si_factor(unit, Dimension::Time)) {
                    t_col = c;
                    t_factor = *f;
                } else if (auto g = units::si_factor(unit, Dimension::Pressure)) {
                    p_factor = *g;
                } else {
                    throw InputError(fmt::format("{}: header column '{}': unit '{}' is neither a time ({}) nor a "
                                                 "pressure ({})",
                                                 where, trim(cells[static_cast<std::size_t>(c)]), unit,
                                                 units::accepted_units(Dimension::Time),
                                                 units::accepted_units(Dimension::Pressure)));
                }
            }
            if (t_col < 0 || p_factor == 0.0)
                throw InputError(fmt::format("{}: the header needs one time column and one pressure column", where));
            have_header = true;
            continue;
        }
        const auto t = plain_number(cells[static_cast<std::size_t>(t_col)]);
        const auto p = plain_number(cells[static_cast<std::size_t>(1 - t_col)]);
        if (!t || !p)
            throw InputError(fmt::format("{}: '{}' is not two finite numbers (units belong in the header)", where, s));
        h.t_s.push_back(*t * t_factor);
        h.p_Pa.push_back(*p * p_factor);
    }
    if (!have_header) throw InputError(fmt::format("{}: empty pressure history file (no header, no points)", name));
    validate(h, name);
    return h;
}

PressureHistory read_pressure_history_csv(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw InputError(fmt::format("{}: cannot open pressure history file", path));
    std::stringstream ss;
    ss << in.rdbuf();
    return parse_pressure_history_csv(ss.str(), path);
}

PressureHistory parse_pressure_history(const std::string& value, std::string_view where) {
    std::error_code ec;
    if (!value.empty() && std::filesystem::is_regular_file(value, ec)) return read_pressure_history_csv(value);
    if (!trim(value).empty() && value.find(':') == std::string::npos)
        throw InputError(fmt::format("{}: '{}' is neither a readable file nor a t_ns:p_GPa list", where, value));
    return parse_pressure_history_inline(value, where);
}

} // namespace shockdem::io
