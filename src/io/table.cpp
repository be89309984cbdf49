#include "io/table.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <fmt/format.h>
#include <ostream>

namespace shockdem::io {

TableFormat parse_table_format(const std::string& name) {
    if (name == "human") return TableFormat::Human;
    if (name == "csv") return TableFormat::Csv;
    throw InputError(fmt::format("--format: unknown format '{}' (use human or csv)", name));
}

void Table::add_row(std::vector<std::string> cells) {
    cells.resize(columns_.size());
    rows_.push_back(std::move(cells));
}

std::string format_number(double v, int digits) { return fmt::format("{:.{}g}", v, digits); }

std::string csv_escape(const std::string& cell) {
    if (cell.find_first_of(",\"\n") == std::string::npos) return cell;
    std::string out = "\"";
    for (char c : cell) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + "\"";
}

void Table::print(std::ostream& out, TableFormat format) const {
    if (format == TableFormat::Csv) {
        auto line = [&](const std::vector<std::string>& cells) {
            for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << csv_escape(cells[i]);
            out << '\n';
        };
        line(columns_);
        for (const auto& r : rows_) line(r);
        return;
    }
    std::vector<std::size_t> width(columns_.size());
    for (std::size_t i = 0; i < columns_.size(); ++i) width[i] = columns_[i].size();
    for (const auto& r : rows_)
        for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], r[i].size());
    auto line = [&](const std::vector<std::string>& cells) {
        std::string s;
        for (std::size_t i = 0; i < cells.size(); ++i) {
            s += cells[i];
            if (i + 1 < cells.size()) s += std::string(width[i] - cells[i].size() + 2, ' ');
        }
        out << s << '\n';
    };
    line(columns_);
    std::vector<std::string> rule;
    for (auto w : width) rule.emplace_back(w, '-');
    line(rule);
    for (const auto& r : rows_) line(r);
}

} // namespace shockdem::io
