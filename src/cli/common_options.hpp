#pragma once
// Options shared by several commands: --material and --format.
#include "io/material_file.hpp"
#include "io/table.hpp"

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>

namespace shockdem::cli {

struct MaterialOption {
    std::string path;  // empty: the shipped materials/iron.toml
    void add_to(CLI::App& cmd);
    // Loads the material and writes its derivations ("# H0(epsilon) = ...") to `notes`.
    io::MaterialFile load(std::ostream& notes) const;
};

struct FormatOption {
    std::string name = "human";
    void add_to(CLI::App& cmd);
    io::TableFormat format() const { return io::parse_table_format(name); }
    // Where notes go: stdout for the human table, stderr for CSV so stdout stays machine-readable.
    std::ostream& notes_stream() const;
};

} // namespace shockdem::cli
