#pragma once
// The one range check every deck and material key goes through: a value must be finite and inside the physical
// range stated in docs/deck.md and docs/material-file.md, else InputError "<file:line:col: key 'a.b'>: <what>
// must be in [lo, hi] <unit>, got <v>". The bounds are wide (they reject typing errors, overflow and values
// that would make the arithmetic degenerate), not a statement of where the model is accurate.
#include "io/toml_reader.hpp"

#include <string_view>

namespace shockdem::io {

enum class Bound { Closed, Open };  // whether the bound itself is allowed

struct Range {
    double lo, hi;
    Bound lo_kind = Bound::Closed, hi_kind = Bound::Closed;
    // Values are stated in this unit in messages (SI value / scale), e.g. {1e-6, "um"}.
    double scale = 1.0;
    std::string_view unit = "";
};

// Throws InputError naming t.where(key) unless v is finite and in r; returns v.
double in_range(const TomlTable& t, std::string_view key, double v, const Range& r, std::string_view what);
// Same, for a location string that is already formatted (e.g. a deck key checked after loading).
double in_range_at(const std::string& where, double v, const Range& r, std::string_view what);

} // namespace shockdem::io
