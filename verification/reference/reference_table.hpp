#pragma once
// The independent reference table: verification/reference/reference_table.csv, written by
// verification/reference/make_reference_table.py (a second implementation of the study's model in Python/mpmath,
// Table 1 typed in; nothing from shockdem). Rows `name,arg,value,unit`; a scalar has an empty arg, a curve one
// row per abscissa. Read once from the source tree (the path is compiled in, like data/); a missing or malformed
// file throws InputError naming it, so every row that needs it FAILs.
#include <filesystem>
#include <string>

namespace shockdem::verification::reference {

std::filesystem::path table_path();

// The scalar `name`.
double value(const std::string& name);
// The curve `name` at exactly this abscissa (to 1e-9 relative).
double value_at(const std::string& name, double arg);
// The curve `name` linearly interpolated at `arg`; throws outside the tabulated range.
double interpolate(const std::string& name, double arg);

} // namespace shockdem::verification::reference
