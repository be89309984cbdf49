#pragma once
// The thread count of the OpenMP loops (mechanics here, the coupling's per-element loops elsewhere), set in one
// place. OpenMP keeps the count per calling thread: the process's main thread gets it from set_threads(); a
// thread that runs a simulation of its own (hugoniot / converge / poly --jobs workers) calls adopt_threads()
// first, so its loops use the same setting. Results never depend on the count (every parallel loop is either
// per element / per pair, or a reduction over fixed blocks: block_sum.hpp).
#include "core/parallel.hpp"

#include <cstddef>

namespace shockdem::dem {

// Elements below which the loops run on one thread: shockdem::min_parallel_elements() (core/parallel.hpp).
using shockdem::min_parallel_elements;

// Processors available to this process (at least 1): its affinity mask, or the share set_core_share() recorded.
int available_cores();
// Concurrent runs of a sweep: `jobs` if > 0, else one per available core.
inline unsigned jobs_or_cores(unsigned jobs) { return jobs > 0 ? jobs : static_cast<unsigned>(available_cores()); }
// Several processes share this machine's cores without an affinity mask each (MPI ranks started unbound): this one's
// share is n (>= 1) of them.
void set_core_share(int n);
// Threads per run: `requested` if > 0, else all cores shared among `jobs` concurrent runs, max(1, cores / jobs).
int default_threads(int requested, int jobs);
// Records n (>= 1) as the process's setting and applies it to the calling thread.
void set_threads(int n);
// Applies the recorded setting to the calling thread (the first call of a worker, one of `jobs` concurrent runs);
// without a recorded setting (a command without --threads, e.g. verify) the default share max(1, cores / jobs).
void adopt_threads(int jobs = 1);
// The recorded setting (available_cores() until set_threads is called).
int threads();

} // namespace shockdem::dem
