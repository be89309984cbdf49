#include "run/parallel_runs.hpp"

#include "core/task_pool.hpp"
#include "dem/threads.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace shockdem::run {

void for_each_in_parallel(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& body) {
    std::vector<std::exception_ptr> errors(n);
    std::atomic<std::size_t> next{0};
    std::atomic<bool> stop{false};
    jobs = static_cast<unsigned>(std::min<std::size_t>(std::max(1u, jobs), std::max<std::size_t>(n, 1)));
    const std::function<void()> claim = [&] {
        for (;;) {
            if (stop) return;
            const std::size_t i = next++;
            if (i >= n) return;
            try {
                body(i);
            } catch (...) {
                errors[i] = std::current_exception();
                stop = true;
            }
        }
    };
    if (TaskPool* pool = TaskPool::current()) {
        // Inside a pool (shockdem verify): its workers are the threads, with the pool's OpenMP setting.
        pool->share(jobs - 1, claim);
    } else if (jobs <= 1) {
        dem::adopt_threads(1);
        claim();
    } else {
        std::vector<std::thread> threads;
        for (unsigned k = 0; k < jobs; ++k)
            threads.emplace_back([&] {
                // This thread's OpenMP loops: the process's --threads setting.
                dem::adopt_threads(static_cast<int>(jobs));
                claim();
            });
        for (auto& t : threads) t.join();
    }
    for (const auto& e : errors)
        if (e) std::rethrow_exception(e);
}

} // namespace shockdem::run
