#include "dem/threads.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>

namespace shockdem::dem {
namespace {
std::atomic<int> g_threads{0};  // 0: not set
std::atomic<int> g_core_share{0};  // 0: the affinity mask's cores
} // namespace

int available_cores() {
    const int share = g_core_share;
    return std::max(1, share > 0 ? std::min(share, omp_get_num_procs()) : omp_get_num_procs());
}

void set_core_share(int n) { g_core_share = std::max(1, n); }

int default_threads(int requested, int jobs) {
    if (requested > 0) return requested;
    return std::max(1, available_cores() / std::max(1, jobs));
}

void set_threads(int n) {
    g_threads = std::max(1, n);
    omp_set_num_threads(g_threads);
}

void adopt_threads(int jobs) {
    const int n = g_threads;
    omp_set_num_threads(n > 0 ? n : default_threads(0, jobs));
}

int threads() {
    const int n = g_threads;
    return n > 0 ? n : available_cores();
}

} // namespace shockdem::dem
