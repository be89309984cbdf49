#pragma once
// Each CLI subcommand family registers itself on the CLI11 app. A command's callback does the work and sets
// `exit_code`; errors are thrown (InputError -> exit 2, other errors -> exit 1) and reported by main() as one
// line on stderr. Commands translate CLI values (GPa, K, J/g as the help says) to SI at this boundary.
#include <CLI/CLI.hpp>

#include <string>

namespace shockdem::cli {

struct CliState {
    int exit_code = 0;
};

void add_thermo_commands(CLI::App& app, CliState& state);
void add_verify_command(CLI::App& app, CliState& state);

} // namespace shockdem::cli
