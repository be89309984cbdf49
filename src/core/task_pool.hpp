#pragma once
// A fixed set of worker threads for independent jobs that may start independent jobs of their own: the verification
// suite's cases (shockdem verify --jobs) and the runs of a study inside a case. Nested work joins the same workers
// instead of starting threads of its own, so everything run through one pool keeps at most workers() threads busy,
// whatever the nesting: the cores are never oversubscribed.
//
// Two kinds of work:
//  - tasks (submit): top-level jobs, started by free workers in the order submitted (the caller orders them);
//  - shared loops (share): a worker runs a claim loop itself and offers it to up to `helpers` other workers. Offers
//    go ahead of every queued task, so the jobs already started finish before new ones start.
// A worker waiting for the helpers of its own loop does other work meanwhile (offers, then tasks), so no core idles
// while work is queued. Hence a job must not wait in share() while it holds something a task might wait for: the
// verification suite's shared runs (verification/run_cache.hpp) are computed without loops on the pool.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace shockdem {

class TaskPool {
public:
    // `on_worker_start` runs first on every worker thread (e.g. to set its OpenMP thread count).
    explicit TaskPool(unsigned workers, std::function<void()> on_worker_start = {});
    ~TaskPool();  // finishes the queued tasks, then joins the workers
    TaskPool(const TaskPool&) = delete;
    TaskPool& operator=(const TaskPool&) = delete;

    unsigned workers() const { return static_cast<unsigned>(threads_.size()); }
    void submit(std::function<void()> task);
    // Blocks until every submitted task has finished; then rethrows the first exception a task let escape.
    void wait();
    // On a worker of this pool: runs claim_loop on this thread and on up to `helpers` idle workers, and returns once
    // every copy that started has returned. claim_loop takes its items from shared state and returns when none is
    // left; a copy can start after the others have taken everything and must then return at once. Copies that have
    // not started when this thread's own copy returns never start. An exception from a copy is rethrown here.
    void share(unsigned helpers, const std::function<void()>& claim_loop);
    // The pool whose worker the calling thread is; nullptr on any other thread.
    static TaskPool* current();

private:
    struct Offer {
        const std::function<void()>* loop = nullptr;
        unsigned takers_left = 0;  // helpers that may still take it
        unsigned running = 0;      // helpers running it now
        bool closed = false;       // the offering thread's own copy has returned: no new copy starts
        std::exception_ptr error;
    };
    void work();
    // With the lock held: take the first open offer (the first task) and run it unlocked. False if there is none.
    bool run_one_offer(std::unique_lock<std::mutex>& lock);
    bool run_one_task(std::unique_lock<std::mutex>& lock);

    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::shared_ptr<Offer>> offers_;
    std::deque<std::function<void()>> tasks_;
    std::size_t unfinished_ = 0;  // submitted tasks that have not finished
    bool stopping_ = false;
    std::exception_ptr error_;
    std::function<void()> on_worker_start_;
    std::vector<std::thread> threads_;
};

} // namespace shockdem
