#pragma once
// The experimental Hugoniot points shipped with the project (data/iron_hugoniot_experiments.csv, data/README.md):
// one loader for every case that compares with them. SHOCKDEM_DATA_DIR, if set, replaces the data/ directory
// (tests use it to take the file away).
#include <filesystem>
#include <string>
#include <vector>

namespace shockdem::verification {

struct Experiment {
    double up_km_s, us_km_s, p_GPa, v_over_v0;
    std::string source;
};

// Throws InputError naming the file (and line) when it cannot be opened, a row does not parse, or it holds no
// data rows.
std::vector<Experiment> load_experiments(const std::filesystem::path& file);

std::filesystem::path data_dir();
inline std::filesystem::path experiments_file() { return data_dir() / "iron_hugoniot_experiments.csv"; }

} // namespace shockdem::verification
