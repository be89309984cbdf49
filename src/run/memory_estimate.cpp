#include "run/memory_estimate.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

namespace shockdem::run {
namespace {

std::atomic<double> g_limit{-1.0};  // < 0: not set (use available memory)

double available_bytes() {
    std::ifstream in("/proc/meminfo");
    std::string key, unit;
    double kb = 0;
    while (in >> key >> kb >> unit)
        if (key == "MemAvailable:") return kb * 1024.0;
    return 0.0;
}

} // namespace

std::string format_bytes(double b) {
    if (b >= 1024.0 * 1024 * 1024) return fmt::format("{:.3g} GiB", b / (1024.0 * 1024 * 1024));
    return fmt::format("{:.3g} MiB", b / (1024.0 * 1024));
}

std::string MemoryEstimate::describe() const {
    return fmt::format("{} ({:.3g} elements, {:.3g} snapshots x {:.3g} profile bins)", format_bytes(bytes), elements,
                       snapshots, profile_bins);
}

MemoryEstimate estimate_memory(const io::Deck& deck) {
    const auto& g = deck.geometry;
    MemoryEstimate e;
    const double len = g.setup == io::SetupKind::FlyerPlate ? g.flyer_length_m + g.target_length_m : g.body_length_m;
    e.elements = len * g.width_m / (0.8660254037844386 * g.element_diameter_m * g.element_diameter_m);
    e.snapshots = std::floor(deck.run.end_time_s / deck.run.snapshot_interval_s) + 2.0;
    // The analysed body spans at most the whole length; it may spread as the run goes (spall): allow 2x.
    e.profile_bins = 2.0 * len / deck.run.profile_bin_m + 2.0;
    const double per_element = kBytesPerElement + (deck.material.transition ? kBytesPerElementTransition : 0.0);
    e.bytes = kBaseBytes + e.elements * per_element + e.snapshots * e.profile_bins * 8.0 * sizeof(double);
    return e;
}

MemoryEstimate estimate_bench_memory(double elements) {
    MemoryEstimate e;
    e.elements = elements;
    e.bytes = kBaseBytes + elements * kBytesPerElement;
    return e;
}

void set_memory_limit(double bytes) { g_limit = bytes; }

double memory_limit() {
    const double l = g_limit.load();
    return l >= 0.0 ? l : available_bytes();
}

void check_memory(const MemoryEstimate& e, double copies, const std::string& where) {
    const double limit = memory_limit();
    if (!(limit > 0.0)) return;
    const double need = e.bytes * copies;
    if (need <= limit) return;
    const bool explicit_limit = g_limit.load() >= 0.0;
    const std::string estimate =
        copies > 1 ? fmt::format("{} x {} runs in parallel = {}", e.describe(), copies, format_bytes(need)) : e.describe();
    throw InputError(fmt::format("{}: estimated memory {} exceeds the limit {} ({}; change it with --max-memory)", where,
                                 estimate, format_bytes(limit),
                                 explicit_limit ? "given by --max-memory" : "the machine's available memory"));
}

double parse_memory_size(const std::string& option, const std::string& text) {
    double v = 0;
    const char* b = text.data();
    const char* end = text.data() + text.size();
    const auto r = std::from_chars(b, end, v);
    std::string unit(r.ptr, end);
    unit.erase(std::remove(unit.begin(), unit.end(), ' '), unit.end());
    double f = 0;
    if (unit.empty() || unit == "B") f = 1;
    else if (unit == "K" || unit == "KB" || unit == "KiB" || unit == "kB" || unit == "k") f = 1024.0;
    else if (unit == "M" || unit == "MB" || unit == "MiB") f = 1024.0 * 1024;
    else if (unit == "G" || unit == "GB" || unit == "GiB") f = 1024.0 * 1024 * 1024;
    else if (unit == "T" || unit == "TB" || unit == "TiB") f = 1024.0 * 1024 * 1024 * 1024;
    const double bytes = v * f;
    if (r.ec != std::errc() || f == 0 || !std::isfinite(bytes) || !(bytes > 0) || bytes > 1.0e18)
        throw InputError(fmt::format("{}: '{}' is not a memory size (e.g. 4GiB, 512MB, 2G; at most 1e18 bytes)", option, text));
    return bytes;
}

} // namespace shockdem::run
