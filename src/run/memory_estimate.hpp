#pragma once
// Size and memory of a run, estimated from the deck before anything is allocated, so that a geometry that
// cannot fit (width = "9 m", a diameter typed in the wrong unit) stops at once with exit 2 and the estimate
// instead of filling the machine and dying in std::bad_alloc. The per-element costs are measured peak RSS of
// `shockdem run`, rounded up about 2x (measured: 20 MB at 4.9k elements, +430 B per element; +200 B per element
// with the transition coupled, which also keeps CVODE integrators for transforming elements).
#include "io/deck.hpp"

#include <string>

namespace shockdem::run {

struct MemoryEstimate {
    double elements = 0;
    double snapshots = 0;
    double profile_bins = 0;   // per snapshot (kept in memory for the shock analysis)
    double bytes = 0;
    std::string describe() const;  // "2.1 GiB (1.3e7 elements, 41 snapshots x 710 bins)"
};

// Bytes per element of the mechanics (particles, bonds, contacts, caches, snapshot buffers), and the extra with
// the transition coupled (kinetics state, CVODE integrators of transforming elements).
inline constexpr double kBytesPerElement = 1000.0;
inline constexpr double kBytesPerElementTransition = 1500.0;
inline constexpr double kBaseBytes = 32.0 * 1024 * 1024;  // program, bond tables, HDF5

MemoryEstimate estimate_memory(const io::Deck& deck);
MemoryEstimate estimate_bench_memory(double elements);

// The limit runs are checked against: --max-memory if set (set_memory_limit), else the machine's available
// memory (MemAvailable in /proc/meminfo); 0 = unknown (no check).
void set_memory_limit(double bytes);
double memory_limit();
// Throws InputError "<where>: estimated memory ... exceeds the limit ... (--max-memory ...)" when `copies`
// concurrent runs of this estimate do not fit.
void check_memory(const MemoryEstimate& e, double copies, const std::string& where);

// "4GiB", "512 MB", "2G", "1e9" (bytes) -> bytes; InputError naming `option` otherwise.
double parse_memory_size(const std::string& option, const std::string& text);
std::string format_bytes(double bytes);

} // namespace shockdem::run
