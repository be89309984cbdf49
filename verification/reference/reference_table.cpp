#include "verification/reference/reference_table.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::verification::reference {
namespace {

struct Table {
    std::map<std::string, double> scalars;
    std::map<std::string, std::vector<std::pair<double, double>>> curves;  // sorted by abscissa
};

Table load(const std::filesystem::path& file) {
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("{}: cannot open the independent reference table (make it with "
                                          "verification/reference/make_reference_table.py)", file.string()));
    Table t;
    std::string line;
    int line_no = 0;
    bool header = false;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty() || line[0] == '#') continue;
        if (!header) {
            if (line != "name,arg,value,unit") throw InputError(fmt::format("{}:{}: expected the header name,arg,value,unit", file.string(), line_no));
            header = true;
            continue;
        }
        std::vector<std::string> c;
        std::stringstream ss(line);
        std::string cell;
        while (std::getline(ss, cell, ',')) c.push_back(cell);
        if (c.size() != 4) throw InputError(fmt::format("{}:{}: expected 4 columns", file.string(), line_no));
        try {
            const double v = std::stod(c[2]);
            if (c[1].empty()) t.scalars[c[0]] = v;
            else t.curves[c[0]].emplace_back(std::stod(c[1]), v);
        } catch (const std::exception&) {
            throw InputError(fmt::format("{}:{}: a number does not parse", file.string(), line_no));
        }
    }
    if (t.scalars.empty()) throw InputError(fmt::format("{}: no rows", file.string()));
    for (auto& [name, pts] : t.curves) std::sort(pts.begin(), pts.end());
    return t;
}

const Table& table() {
    static const Table t = load(table_path());
    return t;
}

const std::vector<std::pair<double, double>>& curve(const std::string& name) {
    const auto it = table().curves.find(name);
    if (it == table().curves.end())
        throw InputError(fmt::format("{}: no curve '{}'", table_path().string(), name));
    return it->second;
}

} // namespace

std::filesystem::path table_path() {
    return std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "verification" / "reference" / "reference_table.csv";
}

double value(const std::string& name) {
    const auto it = table().scalars.find(name);
    if (it == table().scalars.end()) throw InputError(fmt::format("{}: no value '{}'", table_path().string(), name));
    return it->second;
}

double value_at(const std::string& name, double arg) {
    for (const auto& [x, v] : curve(name))
        if (std::abs(x - arg) <= 1e-9 * std::max(1.0, std::abs(arg))) return v;
    throw InputError(fmt::format("{}: curve '{}' has no row at {}", table_path().string(), name, arg));
}

double interpolate(const std::string& name, double arg) {
    const auto& pts = curve(name);
    if (pts.size() < 2 || !(arg >= pts.front().first && arg <= pts.back().first))
        throw InputError(fmt::format("{}: {} outside the range of curve '{}'", table_path().string(), arg, name));
    const auto hi = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lower_bound(pts.begin(), pts.end(), std::make_pair(arg, -HUGE_VAL)) - pts.begin()));
    const auto& [x0, y0] = pts[hi - 1];
    const auto& [x1, y1] = pts[hi];
    return y0 + (y1 - y0) * (arg - x0) / (x1 - x0);
}

} // namespace shockdem::verification::reference
