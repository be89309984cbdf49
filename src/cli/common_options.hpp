#pragma once
// Options shared by several commands: --material and --format.
#include "analysis/poly/seed_spread.hpp"
#include "io/material_file.hpp"
#include "io/table.hpp"

#include <CLI/CLI.hpp>

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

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

// Runs scripts/<script> (a matplotlib plotting script) with `args` as an argument vector (no shell: any path is
// passed verbatim). The interpreter is $SHOCKDEM_PYTHON, else Debian's /usr/bin/python3 (which has
// python3-matplotlib; a user's PATH may put another python3 first), else python3. A failed script is an error:
// std::runtime_error "<option>: plotting script <script> failed (exit N); <what_is_kept>" (exit code 1).
void run_python_script(const std::string& option, const std::string& script, const std::vector<std::string>& args,
                       const std::string& what_is_kept);
// That interpreter, and whether it can import matplotlib (checked quietly, so a missing module is one line of
// ours rather than a Python traceback).
std::string python_interpreter();
bool python_has_matplotlib();
// std::runtime_error "<option>: '<interpreter>' cannot import matplotlib (...); <what_is_kept>" (exit 1) unless it can:
// the plotting options check this once, after their data files are written.
void require_matplotlib(const std::string& option, const std::string& what_is_kept);

// Validator for an integer option, applied to the text before CLI11 converts it (its conversion saturates
// silently: --n 99999999999999999999 became LONG_MAX): an exact decimal integer in [lo, hi], else exit 2 with
// "<option>: must be an integer in [lo, hi], got '<text>'".
CLI::Validator integer_in(long long lo, long long hi);
// The same for a real option: a decimal number (digits, an optional point and exponent; not empty, not hex, not
// inf/nan) in [lo, hi], else exit 2 with "<option>: must be a number in [lo, hi] <unit>, got '<text>'". CLI11's own
// conversion reads "" as 0 and "0x10" as 16.
CLI::Validator number_in(double lo, double hi, const std::string& unit);

// --max-memory on the commands that allocate a simulation (run, hugoniot, converge, bench mechanics): the limit
// the memory estimate is checked against (default: the machine's available memory); run/memory_estimate.hpp.
void add_max_memory_option(CLI::App& cmd);

// --jobs and --threads: a whole number from 1 to 1024, else InputError "<option>: '<text>' is not a number of
// threads (a whole number from 1 to 1024)" (exit 2; CLI11's own integer conversion would take "2.5" or "-1"
// with a generic message). Empty text: 0, the caller's default.
unsigned parse_thread_count(const std::string& option, const std::string& text);
// --jobs of the sweep commands (hugoniot, ramp) with `runs` runs on this process (its MPI rank's share,
// run::runs_of_this_rank): parse_thread_count, empty meaning one per core of this process (dem::available_cores: its
// affinity mask, or its share of the machine among MPI ranks); at most `runs`, at least 1.
unsigned parse_jobs(const std::string& text, std::size_t runs);

// --threads on the commands that run simulations (run, hugoniot, converge, poly, bench ...): OpenMP threads per
// run. Results do not depend on it (docs/performance.md).
struct ThreadsOption {
    std::string text;  // empty: all cores, shared among the command's concurrent runs
    void add_to(CLI::App& cmd);
    // Parses the value and sets it for this process (dem::set_threads); without --threads each of `jobs`
    // concurrent runs gets max(1, cores / jobs). Returns the threads per run.
    unsigned apply(unsigned jobs = 1) const;
};

// Command-line number lists ("200,400", "100:600:100"): the fields of `text` between `sep`, and one field as a
// finite number, else InputError "<option>: '<text>' is not a number<unit_note>".
std::vector<std::string> split_fields(const std::string& text, char sep);
double parse_finite_number(const std::string& option, const std::string& text, const std::string& unit_note);

// Kinetics orders "1,2" (poly, converge): each 1 or 2, else InputError naming `option`; empty text: none.
std::vector<int> parse_kinetics_orders(const std::string& option, const std::string& text);

// "mean ± spread" of a seed statistic in a display unit (scale: factor from SI), "n/a" without a value.
std::string format_mean_spread(const analysis::MeanSpread& m, double scale, int digits = 3);

} // namespace shockdem::cli
