#include "io/input_ranges.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::io {

double in_range_at(const std::string& where, double v, const Range& r, std::string_view what) {
    const bool lo_ok = r.lo_kind == Bound::Closed ? v >= r.lo : v > r.lo;
    const bool hi_ok = r.hi_kind == Bound::Closed ? v <= r.hi : v < r.hi;
    if (std::isfinite(v) && lo_ok && hi_ok) return v;
    const std::string unit = r.unit.empty() ? std::string() : " " + std::string(r.unit);
    throw InputError(fmt::format("{}: {} must be in {}{:g}, {:g}{}{}, got {:g}{}", where, what,
                                 r.lo_kind == Bound::Closed ? "[" : "(", r.lo / r.scale, r.hi / r.scale,
                                 r.hi_kind == Bound::Closed ? "]" : ")", unit, v / r.scale, unit));
}

double in_range(const TomlTable& t, std::string_view key, double v, const Range& r, std::string_view what) {
    return in_range_at(t.where(key), v, r, what);
}

} // namespace shockdem::io
