#include "verification/experiment_data.hpp"

#include "core/error.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::verification {

std::vector<Experiment> load_experiments(const std::filesystem::path& file) {
    std::vector<Experiment> out;
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("{}: cannot open the experimental Hugoniot data", file.string()));
    std::string line;
    bool header = false;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty() || line[0] == '#') continue;
        if (!header) {
            header = true;  // porosity_m,up_km_s,us_km_s,p_GPa,compression_rho_over_rho0,v_over_v0,source
            continue;
        }
        std::vector<std::string> c;
        std::stringstream ss(line);
        std::string cell;
        for (int k = 0; k < 6 && std::getline(ss, cell, ','); ++k) c.push_back(cell);
        std::getline(ss, cell);
        if (c.size() < 6) throw InputError(fmt::format("{}:{}: expected 7 columns", file.string(), line_no));
        if (!cell.empty() && cell.front() == '"') cell = cell.substr(1, cell.size() - 2);
        try {
            out.push_back({std::stod(c[1]), std::stod(c[2]), std::stod(c[3]), std::stod(c[5]), cell});
        } catch (const std::exception&) {
            throw InputError(fmt::format("{}:{}: a number column does not parse", file.string(), line_no));
        }
    }
    if (out.empty()) throw InputError(fmt::format("{}: no data rows", file.string()));
    return out;
}

std::filesystem::path data_dir() {
    if (const char* d = std::getenv("SHOCKDEM_DATA_DIR"); d && *d) return d;
    return std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "data";
}

} // namespace shockdem::verification
