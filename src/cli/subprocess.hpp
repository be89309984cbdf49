#pragma once
// Runs a program from an argument vector (posix_spawnp): no shell, so a path with quotes, spaces, `$(...)` or
// `;` is passed verbatim and never interpreted. Used for the matplotlib plotting scripts.
#include <string>
#include <vector>

namespace shockdem::cli {

// Runs argv[0] (searched in PATH when it has no '/') with argv, waits for it and returns its exit status;
// 127 when it cannot be started, 128 + signal when a signal ended it. quiet: stdout and stderr go to /dev/null.
int run_program(const std::vector<std::string>& argv, bool quiet = false);

} // namespace shockdem::cli
