#include "cli/common_options.hpp"

#include "cli/subprocess.hpp"
#include "core/error.hpp"
#include "dem/threads.hpp"
#include "run/memory_estimate.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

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

std::string python_interpreter() {
    if (const char* env = std::getenv("SHOCKDEM_PYTHON")) return env;
    if (std::filesystem::exists("/usr/bin/python3")) return "/usr/bin/python3";
    return "python3";
}

bool python_has_matplotlib() { return run_program({python_interpreter(), "-c", "import matplotlib"}, true) == 0; }

void require_matplotlib(const std::string& option, const std::string& what_is_kept) {
    if (!python_has_matplotlib())
        throw std::runtime_error(fmt::format("{}: '{}' cannot import matplotlib (install python3-matplotlib or set "
                                             "SHOCKDEM_PYTHON); {}",
                                             option, python_interpreter(), what_is_kept));
}

void run_python_script(const std::string& option, const std::string& script, const std::vector<std::string>& args,
                       const std::string& what_is_kept) {
    std::vector<std::string> argv{python_interpreter(), std::string(SHOCKDEM_SOURCE_DIR) + "/scripts/" + script};
    argv.insert(argv.end(), args.begin(), args.end());
    if (const int rc = run_program(argv); rc != 0)
        throw std::runtime_error(fmt::format("{}: plotting script {} failed (exit {}{}); {}", option, script, rc,
                                             rc == 127 ? ": " + python_interpreter() + " not found" : "", what_is_kept));
}

CLI::Validator integer_in(long long lo, long long hi) {
    return CLI::Validator(
        [lo, hi](std::string& text) -> std::string {
            long long v = 0;
            const char* b = text.data();
            const char* e = b + text.size();
            if (b != e && *b == '+') ++b;
            const auto r = std::from_chars(b, e, v);
            if (r.ec == std::errc() && r.ptr == e && v >= lo && v <= hi) return {};
            return fmt::format("must be an integer in [{}, {}], got '{}'", lo, hi, text);
        },
        fmt::format("INT in [{}, {}]", lo, hi));
}

CLI::Validator number_in(double lo, double hi, const std::string& unit) {
    const std::string range = fmt::format("[{:g}, {:g}]{}{}", lo, hi, unit.empty() ? "" : " ", unit);
    return CLI::Validator(
        [lo, hi, range](std::string& text) -> std::string {
            // std::from_chars as parse_finite_number and integer_in: decimal only (no hex, no "" or inf/nan once
            // isfinite is asked), the whole text; a leading '+' as integer_in allows it.
            double v = 0.0;
            const char* b = text.data();
            const char* e = b + text.size();
            if (b != e && *b == '+') ++b;
            const auto r = std::from_chars(b, e, v);
            if (r.ec == std::errc() && r.ptr == e && std::isfinite(v) && v >= lo && v <= hi) return {};
            return fmt::format("must be a number in {}, got '{}'", range, text);
        },
        fmt::format("NUMBER in {}", range));
}

void add_max_memory_option(CLI::App& cmd) {
    cmd.add_option_function<std::string>(
        "--max-memory",
        [](const std::string& v) { run::set_memory_limit(run::parse_memory_size("--max-memory", v)); },
        "memory the run may use, e.g. 8GiB (default: the machine's available memory); a deck whose estimate exceeds "
        "it stops before allocating (exit 2)");
}

unsigned parse_thread_count(const std::string& option, const std::string& text) {
    if (text.empty()) return 0;
    long long v = 0;
    const auto* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || v < 1 || v > 1024)
        throw InputError(fmt::format("{}: '{}' is not a number of threads (a whole number from 1 to 1024)", option, text));
    return static_cast<unsigned>(v);
}

void ThreadsOption::add_to(CLI::App& cmd) {
    cmd.add_option("--threads", text, "threads per run (default: all cores, divided among --jobs runs); results do not "
                                      "depend on it");
}

unsigned ThreadsOption::apply(unsigned jobs) const {
    const int n = dem::default_threads(static_cast<int>(parse_thread_count("--threads", text)), static_cast<int>(jobs));
    dem::set_threads(n);
    return static_cast<unsigned>(n);
}

unsigned parse_jobs(const std::string& text, std::size_t runs) {
    const unsigned n = parse_thread_count("--jobs", text);
    return static_cast<unsigned>(std::max<std::size_t>(1, std::min<std::size_t>(dem::jobs_or_cores(n), runs)));
}

std::vector<std::string> split_fields(const std::string& text, char sep) {
    std::vector<std::string> out;
    std::size_t p = 0;
    for (;;) {
        const auto c = text.find(sep, p);
        out.push_back(text.substr(p, c == std::string::npos ? std::string::npos : c - p));
        if (c == std::string::npos) return out;
        p = c + 1;
    }
}

double parse_finite_number(const std::string& option, const std::string& text, const std::string& unit_note) {
    double v = 0;
    const auto* end = text.data() + text.size();
    const auto r = std::from_chars(text.data(), end, v);
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
        throw InputError(fmt::format("{}: '{}' is not a number{}", option, text, unit_note));
    return v;
}

std::vector<int> parse_kinetics_orders(const std::string& option, const std::string& text) {
    std::vector<int> out;
    if (text.empty()) return out;
    for (const auto& f : split_fields(text, ',')) {
        const double v = parse_finite_number(option, f, " (kinetics orders are 1 or 2)");
        if (v != 1.0 && v != 2.0) throw InputError(fmt::format("{}: '{}' is not a kinetics order (1 or 2)", option, f));
        out.push_back(static_cast<int>(v));
    }
    return out;
}

std::string format_mean_spread(const analysis::MeanSpread& m, double scale, int digits) {
    if (!std::isfinite(m.mean)) return "n/a";
    return fmt::format("{:.{}g} ± {:.{}g}", m.mean * scale, digits, m.spread * scale, digits);
}

} // namespace shockdem::cli
