#pragma once
// The error types every shockdem module throws. Each carries one human-readable line; the CLI prints it
// on stderr and maps the type to an exit code (InputError -> 2, everything else -> 1). Physics modules
// throw these and never print, abort or return NaN on failure.
#include <stdexcept>
#include <string>

namespace shockdem {

// Anything the user gave us that we cannot accept: a deck or material file, a command-line value.
// The message must name the file (or option), the key and the reason.
class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A numerical method failed to deliver: no bracket, no convergence, an integrator error.
class SolverError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A run stopped by SIGTERM/SIGINT after writing its checkpoint: the CLI prints the line and exits 128 + signal.
class Interrupted : public std::runtime_error {
public:
    Interrupted(int signal_number, const std::string& what) : std::runtime_error(what), signal_number(signal_number) {}
    int signal_number;
};

} // namespace shockdem
