#include "cli/common_options.hpp"

#include <iostream>

namespace shockdem::cli {

void MaterialOption::add_to(CLI::App& cmd) {
    cmd.add_option("--material", path, "two-phase material file (TOML); default: the shipped materials/iron.toml");
}

io::MaterialFile MaterialOption::load() const {
    return io::load_material_file(path.empty() ? io::default_material_path() : std::filesystem::path(path));
}

void MaterialOption::print_derivations(const io::MaterialFile& m, std::ostream& out) {
    for (const auto& d : m.derivations) out << "# " << d << '\n';
}

void FormatOption::add_to(CLI::App& cmd) {
    cmd.add_option("--format", name, "output format: human (aligned table) or csv (header row, one row per line)")
        ->check(CLI::IsMember({"human", "csv"}));
}

std::ostream& FormatOption::notes_stream() const { return name == "csv" ? std::cerr : std::cout; }

} // namespace shockdem::cli
