#pragma once
// Tabular output for every CLI command: an aligned human table (default) or CSV with a header row
// (--format csv), so one code path serves both people and scripts.
#include <iosfwd>
#include <string>
#include <vector>

namespace shockdem::io {

// Markdown: a pipe table for report files (summary.md); not a --format choice.
enum class TableFormat { Human, Csv, Markdown };

TableFormat parse_table_format(const std::string& name);  // "human" | "csv"; throws InputError otherwise

class Table {
public:
    explicit Table(std::vector<std::string> columns) : columns_(std::move(columns)) {}
    void add_row(std::vector<std::string> cells);
    void print(std::ostream& out, TableFormat format) const;
    const std::vector<std::string>& columns() const { return columns_; }
    const std::vector<std::vector<std::string>>& rows() const { return rows_; }

private:
    std::vector<std::string> columns_;
    std::vector<std::vector<std::string>> rows_;
};

// Round-trippable but short: %.*g with `digits` significant digits. A non-finite value formats as "nan"/"inf",
// which Table::add_row refuses (SolverError naming the column): no command prints NaN with exit 0.
std::string format_number(double v, int digits = 6);
// v if finite, else SolverError "<what> is <v>: the computation diverged" (numbers printed outside a Table).
double require_finite(double v, const std::string& what);
// CSV cell with RFC 4180 quoting where needed.
std::string csv_escape(const std::string& cell);

} // namespace shockdem::io
