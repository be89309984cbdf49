// run::for_each_in_parallel inside a task pool (shockdem verify): the loop's bodies run on the pool's workers, not
// on threads of their own, every index once, and the error of the lowest failing index comes back.
#include "core/task_pool.hpp"
#include "run/parallel_runs.hpp"

#include <catch2/catch.hpp>
#include <atomic>
#include <fmt/format.h>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

TEST_CASE("for_each_in_parallel inside a pool runs on the pool's workers", "[run][parallel]") {
    std::mutex lock;
    std::set<std::thread::id> workers, used;
    std::vector<std::atomic<int>> runs(20);  // 4 x 5, each run once by each of the two tasks
    {
        shockdem::TaskPool pool(2, [&] {
            std::lock_guard<std::mutex> g(lock);
            workers.insert(std::this_thread::get_id());
        });
        for (int task = 0; task < 2; ++task)
            pool.submit([&] {
                // Nested: a loop inside a loop, as a study of studies; jobs above the pool's size.
                shockdem::run::for_each_in_parallel(4, 8, [&](std::size_t outer) {
                    shockdem::run::for_each_in_parallel(5, 8, [&](std::size_t inner) {
                        {
                            std::lock_guard<std::mutex> g(lock);
                            used.insert(std::this_thread::get_id());
                        }
                        ++runs[outer * 5 + inner];
                    });
                });
            });
        pool.wait();
    }  // joined: every worker has started
    for (const auto& r : runs) CHECK(r == 2);
    std::lock_guard<std::mutex> g(lock);
    CHECK(workers.size() == 2);
    for (const auto& id : used) CHECK(workers.count(id) == 1);
}

TEST_CASE("for_each_in_parallel inside a pool rethrows the lowest failing index", "[run][parallel]") {
    shockdem::TaskPool pool(2);
    std::string message;
    pool.submit([&] {
        try {
            shockdem::run::for_each_in_parallel(20, 2, [](std::size_t i) {
                if (i == 3 || i == 11) throw std::runtime_error(fmt::format("index {}", i));
            });
        } catch (const std::runtime_error& e) {
            message = e.what();
        }
    });
    pool.wait();
    CHECK(message == "index 3");
}
