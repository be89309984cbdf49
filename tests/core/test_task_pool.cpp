// The task pool of shockdem verify --jobs (core/task_pool.hpp): every task runs once, nested loops run on the
// pool's own workers and never more at once than it has, errors come back to the caller.
#include "core/task_pool.hpp"

#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

using shockdem::TaskPool;

namespace {

// Counts the bodies running at once and the threads that ran them.
struct Occupancy {
    std::atomic<int> now{0}, most{0};
    std::mutex lock;
    std::set<std::thread::id> threads;
    void enter() {
        const int n = ++now;
        int m = most;
        while (n > m && !most.compare_exchange_weak(m, n)) {
        }
        std::lock_guard<std::mutex> g(lock);
        threads.insert(std::this_thread::get_id());
    }
    void leave() { --now; }
};

// A shared loop over `n` items on `pool` from a worker: each item once.
void shared_loop(TaskPool& pool, std::size_t n, unsigned helpers, std::vector<std::atomic<int>>& runs, Occupancy& occ) {
    std::atomic<std::size_t> next{0};
    const std::function<void()> claim = [&] {
        for (std::size_t i = next++; i < n; i = next++) {
            occ.enter();
            volatile double x = 0.0;  // a little work, so that items overlap
            for (int k = 0; k < 20000; ++k) x = x + 1e-3 * k;
            ++runs[i];
            occ.leave();
        }
    };
    pool.share(helpers, claim);
}

} // namespace

TEST_CASE("task pool: every task runs once, the first escaped exception comes back from wait", "[core][pool]") {
    TaskPool pool(2);
    std::vector<std::atomic<int>> runs(50);
    for (std::size_t i = 0; i < runs.size(); ++i) pool.submit([&runs, i] { ++runs[i]; });
    pool.wait();
    for (const auto& r : runs) CHECK(r == 1);
    pool.submit([] { throw std::runtime_error("task failed"); });
    CHECK_THROWS_WITH(pool.wait(), "task failed");
    pool.submit([] {});
    CHECK_NOTHROW(pool.wait());  // the error was handed over once
    CHECK(TaskPool::current() == nullptr);  // not a worker
}

TEST_CASE("task pool: nested loops run on the pool's workers, never more at once than it has", "[core][pool]") {
    for (unsigned workers : {1u, 2u, 3u}) {
        INFO(workers << " workers");
        std::mutex lock;
        std::set<std::thread::id> pool_threads;
        Occupancy occ;
        std::vector<std::vector<std::atomic<int>>> runs;
        for (int t = 0; t < 4; ++t) runs.emplace_back(30);
        std::atomic<int> on_pool{0};
        {
            TaskPool pool(workers, [&] {
                std::lock_guard<std::mutex> g(lock);
                pool_threads.insert(std::this_thread::get_id());
            });
            for (int t = 0; t < 4; ++t)
                pool.submit([&, t, p = &pool] {
                    on_pool += TaskPool::current() == p;
                    // Asks for more helpers than the pool has: the pool's size bounds it.
                    shared_loop(*p, runs[t].size(), 8, runs[t], occ);
                });
            pool.wait();
        }  // joined: every worker has started
        CHECK(on_pool == 4);
        for (const auto& loop : runs)
            for (const auto& r : loop) CHECK(r == 1);
        CHECK(occ.most <= static_cast<int>(workers));
        std::lock_guard<std::mutex> g(lock);
        CHECK(pool_threads.size() == workers);
        for (const auto& id : occ.threads) CHECK(pool_threads.count(id) == 1);
    }
}

TEST_CASE("task pool: an exception in any copy of a shared loop is rethrown by share", "[core][pool]") {
    TaskPool pool(2);
    std::atomic<int> caught{0};
    pool.submit([&] {
        std::atomic<int> next{0};
        const std::function<void()> claim = [&] {
            for (int i = next++; i < 10; i = next++)
                if (i == 7) throw std::runtime_error("item 7");
        };
        try {
            TaskPool::current()->share(1, claim);
        } catch (const std::runtime_error& e) {
            caught += std::string(e.what()) == "item 7";
        }
    });
    pool.wait();
    CHECK(caught == 1);
}

// The owner of a loop whose helper is blocked until another task has run must run that task itself while it waits
// (a waiting worker that ran only offers would hang here, or the helper would give up after 30 s).
TEST_CASE("task pool: a worker waiting for its loop's helpers runs queued tasks", "[core][pool]") {
    TaskPool pool(2);
    std::mutex lock;
    std::condition_variable cv;
    bool helper_entered = false, released = false, timed_out = false;
    pool.submit([&] {
        const auto owner = std::this_thread::get_id();
        std::atomic<int> next{0};
        const std::function<void()> claim = [&] {
            for (int i = next++; i < 2; i = next++) {
                std::unique_lock<std::mutex> g(lock);
                if (std::this_thread::get_id() == owner) {
                    // Wait until the other worker is inside this loop, then queue the task that releases it.
                    timed_out |= !cv.wait_for(g, std::chrono::seconds(30), [&] { return helper_entered; });
                    pool.submit([&] {
                        std::lock_guard<std::mutex> r(lock);
                        released = true;
                        cv.notify_all();
                    });
                } else {
                    helper_entered = true;
                    cv.notify_all();
                    timed_out |= !cv.wait_for(g, std::chrono::seconds(30), [&] { return released; });
                }
            }
        };
        TaskPool::current()->share(1, claim);
    });
    pool.wait();
    CHECK(helper_entered);
    CHECK(released);
    CHECK_FALSE(timed_out);
}
