#pragma once
// Independent runs (impact speeds, resolutions, seeds) on several threads: `hugoniot`, `converge`, `poly`, and the
// studies inside `verify`.
#include <cstddef>
#include <functional>

namespace shockdem::run {

// Calls body(i) for every i in [0, n) on `jobs` threads (jobs <= 1: in the calling thread), handing out indices in
// increasing order. Once a body throws no new index starts; when all threads have joined, the exception of the
// lowest failing index is rethrown. Every index below a failing one has been started, so which error is reported
// does not depend on `jobs`. The bodies must not share mutable state without their own locking.
// On a worker of a TaskPool (core/task_pool.hpp: shockdem verify) the bodies run on the pool's workers, at most `jobs`
// at once, instead of on threads of their own, so nested loops never oversubscribe the cores.
void for_each_in_parallel(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& body);

} // namespace shockdem::run
