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
    io::MaterialFile load() const;
    // Writes the file's derivations ("# H0(epsilon) = ... derived ...") to `out`; commands call it right before
    // their table, so a rejected input prints nothing on stdout.
    static void print_derivations(const io::MaterialFile& m, std::ostream& out);
};

struct FormatOption {
    std::string name = "human";
    void add_to(CLI::App& cmd);
    io::TableFormat format() const { return io::parse_table_format(name); }
    // Where notes go: stdout for the human table, stderr for CSV so stdout stays machine-readable.
    std::ostream& notes_stream() const;
};

} // namespace shockdem::cli
