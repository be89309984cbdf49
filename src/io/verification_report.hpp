#pragma once
// Writes a verification run to a report directory:
//   results.csv, results.json  - every row (id, quantity, measured, reference, tolerance, unit, verdict, note)
//   tables/<id>.csv            - data tables the cases produced (e.g. the phase boundary)
//   figures/<id>.json          - figure data; scripts/plot_report.py renders figures/<id>.png from them
//   report.md                  - the table, the notes, and the figures embedded
#include "io/table.hpp"
#include "verify/runner.hpp"

#include <filesystem>

namespace shockdem::io {

// Rows in the order printed, with their columns as text (shared by the CLI table and the CSV file).
// Machine form (CSV): tolerance is a plain number (empty for REPORT) followed by a tolerance_kind column
// (absolute | relative); human form: one tolerance column such as "±0.005" or "0.5 %".
std::vector<std::string> verification_columns(bool machine = false);
// Machine form: shortest round-trip digits; human form: 7 significant digits.
std::vector<std::string> verification_cells(const verify::CheckRow& r, bool machine = false);

// Every row of a run as a machine table (verification_columns(true) + note): results.csv and `verify --format csv`.
Table verification_csv_table(const verify::RunSummary& run);

// Writes everything but the PNGs; returns the figure JSON files written.
std::vector<std::filesystem::path> write_verification_report(const std::filesystem::path& dir, const verify::RunSummary& run);

} // namespace shockdem::io
