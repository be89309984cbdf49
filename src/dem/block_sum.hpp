#pragma once
// Sums whose value does not depend on the thread count. A plain OpenMP reduction(+:) adds each thread's
// partial sum of a thread-count-dependent chunk, so its rounding changes with the number of threads; here the
// index range is cut into fixed blocks of kBlock terms, each block is summed in index order (by whichever
// thread owns it), and the block sums are added in block order. Max/min reductions need none of this (they are
// exact, so any order gives the same value).
#include "dem/threads.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <cstddef>
#include <vector>

namespace shockdem::dem {

inline constexpr std::size_t kBlock = 4096;

// sum_{i in [0, n)} term(i), deterministically. term must be callable concurrently.
template <class Term>
double block_sum(std::size_t n, Term&& term) {
    const std::size_t nblocks = (n + kBlock - 1) / kBlock;
    if (nblocks <= 1) {
        double s = 0.0;
        for (std::size_t i = 0; i < n; ++i) s += term(i);
        return s;
    }
    std::vector<double> part(nblocks, 0.0);
    const long nb = static_cast<long>(nblocks);
#pragma omp parallel for schedule(static) if (n >= min_parallel_elements())
    for (long blk = 0; blk < nb; ++blk) {
        const std::size_t lo = static_cast<std::size_t>(blk) * kBlock, hi = std::min(n, lo + kBlock);
        double s = 0.0;
        for (std::size_t i = lo; i < hi; ++i) s += term(i);
        part[static_cast<std::size_t>(blk)] = s;
    }
    double s = 0.0;
    for (const double v : part) s += v;
    return s;
}

} // namespace shockdem::dem
