#pragma once
// When a per-element loop goes parallel. A parallel region costs a few microseconds on idle cores, but up to a
// scheduler time slice when the cores are shared with other work (each pass ends in a barrier that waits for the
// slowest thread; measured on the shared 2-core development VM: a 4926-element flyer plate ~8x slower on 2
// threads than on 1). 16384 elements are ~0.5 ms of mechanics per step, enough to carry that, so the mechanics,
// the coupling and the kinetics engine run their loops on one thread below it. The result is the same either way
// (every parallel loop is per element / per pair / per fixed block), which is why tests may lower the threshold to
// run small cases through the parallel paths.
#include <atomic>
#include <cstddef>

namespace shockdem {

inline constexpr std::size_t kDefaultMinParallelElements = 16384;

namespace detail {
inline std::atomic<std::size_t> min_parallel_elements{kDefaultMinParallelElements};
}

// Loops over fewer elements than this run on one thread.
inline std::size_t min_parallel_elements() { return detail::min_parallel_elements.load(std::memory_order_relaxed); }
// For tests (results never depend on it): 0 makes every loop with more than one block parallel.
inline void set_min_parallel_elements(std::size_t n) { detail::min_parallel_elements.store(n, std::memory_order_relaxed); }

} // namespace shockdem
