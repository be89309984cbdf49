#include "io/table.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <ostream>

namespace shockdem::io {

TableFormat parse_table_format(const std::string& name) {
    if (name == "human") return TableFormat::Human;
    if (name == "csv") return TableFormat::Csv;
    throw InputError(fmt::format("--format: unknown format '{}' (use human or csv)", name));
}

namespace {

bool non_finite_text(const std::string& c) {
    std::string s = c;
    if (!s.empty() && (s[0] == '-' || s[0] == '+')) s.erase(0, 1);
    return s == "nan" || s == "inf" || s == "NaN" || s == "Inf" || s == "infinity";
}

// Columns are aligned by characters, not bytes: a UTF-8 continuation byte (10xxxxxx) starts no character.
std::size_t display_width(const std::string& s) {
    return static_cast<std::size_t>(std::count_if(s.begin(), s.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

} // namespace

double require_finite(double v, const std::string& what) {
    if (!std::isfinite(v)) throw SolverError(fmt::format("{} is {}: the computation diverged", what, v));
    return v;
}

void Table::add_row(std::vector<std::string> cells) {
    cells.resize(columns_.size());
    for (std::size_t k = 0; k < cells.size(); ++k)
        if (non_finite_text(cells[k]))
            throw SolverError(fmt::format("column {} of row {} is {}: the computation diverged (outside the model's range?)",
                                          columns_[k], rows_.size() + 1, cells[k]));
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
    if (format == TableFormat::Markdown) {
        auto line = [&](const std::vector<std::string>& cells) {
            out << '|';
            for (const auto& c : cells) {
                out << ' ';
                for (char ch : c) out << (ch == '|' ? "\\|" : std::string(1, ch));
                out << " |";
            }
            out << '\n';
        };
        line(columns_);
        out << '|';
        for (std::size_t i = 0; i < columns_.size(); ++i) out << "---|";
        out << '\n';
        for (const auto& r : rows_) line(r);
        return;
    }
    std::vector<std::size_t> width(columns_.size());
    for (std::size_t i = 0; i < columns_.size(); ++i) width[i] = display_width(columns_[i]);
    for (const auto& r : rows_)
        for (std::size_t i = 0; i < r.size(); ++i) width[i] = std::max(width[i], display_width(r[i]));
    auto line = [&](const std::vector<std::string>& cells) {
        std::string s;
        for (std::size_t i = 0; i < cells.size(); ++i) {
            s += cells[i];
            if (i + 1 < cells.size()) s += std::string(width[i] - display_width(cells[i]) + 2, ' ');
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
