#pragma once
// A prescribed pressure history p(t), piecewise linear between points, as a user writes it:
//   * inline: "t:p,t:p,..." — each number bare (then t is in ns and p in GPa, as the option's name
//     "t_ns:p_GPa" says) or with its unit ("100 ns:20 GPa", "0.1us:200kbar"), units checked by dimension;
//   * a CSV file: a header row naming both columns with units (t_ns,p_GPa  or  "t [ns]","p (GPa)"; the column
//     whose unit is a time is the time), then one "t,p" row per point; '#' starts a comment line.
// Rules: at least two points, every number finite, time strictly increasing. Every violation is an
// InputError naming the option (or file:line), the point and the reason: "missing units", "empty",
// "non-monotone time".
#include <string>
#include <string_view>
#include <vector>

namespace shockdem::io {

struct PressureHistory {
    std::vector<double> t_s;
    std::vector<double> p_Pa;
    std::string source;  // what the user gave, for messages: the option value or the file name
};

// `where` names the option in messages (e.g. "--p-history"). A value that names an existing file is read as
// CSV; otherwise it must be the inline form.
PressureHistory parse_pressure_history(const std::string& value, std::string_view where);
PressureHistory parse_pressure_history_inline(std::string_view spec, std::string_view where);
PressureHistory read_pressure_history_csv(const std::string& path);
PressureHistory parse_pressure_history_csv(std::string_view text, const std::string& display_name);

} // namespace shockdem::io
