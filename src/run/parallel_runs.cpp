#include "run/parallel_runs.hpp"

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
    jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, n));
    auto worker = [&] {
        dem::adopt_threads(static_cast<int>(jobs));  // this thread's OpenMP loops: the process's --threads setting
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
    if (jobs <= 1) {
        worker();
    } else {
        std::vector<std::thread> pool;
        for (unsigned k = 0; k < jobs; ++k) pool.emplace_back(worker);
        for (auto& t : pool) t.join();
    }
    for (const auto& e : errors)
        if (e) std::rethrow_exception(e);
}

} // namespace shockdem::run
