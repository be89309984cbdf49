// STREAM-like triad a[i] = b[i] + s c[i] on arrays far larger than the caches: the memory bandwidth one core
// (or every thread, OMP_NUM_THREADS) sustains, the limit docs/performance.md sets the mechanics' bytes per
// particle-step against. Counts 24 bytes per element (read b and c, write a), as STREAM does (a write-allocate
// read of a would make it 32). Best of 10 repeats.
//   g++ -O3 -fopenmp scripts/stream_triad.cpp -o /tmp/stream_triad && /tmp/stream_triad [MiB per array]
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

int main(int argc, char** argv) {
    const std::size_t mib = argc > 1 ? std::strtoul(argv[1], nullptr, 10) : 256;
    const long n = static_cast<long>(mib * 1024 * 1024 / sizeof(double));
    std::vector<double> a(n), b(n), c(n);
#pragma omp parallel for schedule(static)
    for (long i = 0; i < n; ++i) {  // first touch by the thread that will use the page
        a[i] = 0.0;
        b[i] = 1.0;
        c[i] = 2.0;
    }
    double best = 1e30;
    const double s = 3.0;
    for (int rep = 0; rep < 10; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
#pragma omp parallel for schedule(static)
        for (long i = 0; i < n; ++i) a[i] = b[i] + s * c[i];
        best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("threads %d, %zu MiB per array: triad %.2f GB/s (best of 10; check %g)\n", omp_get_max_threads(), mib,
                24.0 * static_cast<double>(n) / best * 1e-9, a[n / 2]);
    return 0;
}
