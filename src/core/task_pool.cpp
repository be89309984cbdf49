#include "core/task_pool.hpp"

#include <algorithm>
#include <utility>

namespace shockdem {
namespace {
thread_local TaskPool* g_current = nullptr;

// Runs f; what it throws comes back as the result instead.
std::exception_ptr call_catching(const std::function<void()>& f) {
    try {
        f();
    } catch (...) {
        return std::current_exception();
    }
    return nullptr;
}
} // namespace

TaskPool::TaskPool(unsigned workers, std::function<void()> on_worker_start)
    : on_worker_start_(std::move(on_worker_start)) {
    const unsigned n = std::max(1u, workers);
    threads_.reserve(n);
    for (unsigned k = 0; k < n; ++k) threads_.emplace_back([this] { work(); });
}

TaskPool::~TaskPool() {
    {
        std::lock_guard<std::mutex> g(mutex_);
        stopping_ = true;
    }
    changed_.notify_all();
    for (auto& t : threads_) t.join();
}

TaskPool* TaskPool::current() { return g_current; }

void TaskPool::submit(std::function<void()> task) {
    {
        std::lock_guard<std::mutex> g(mutex_);
        tasks_.push_back(std::move(task));
        ++unfinished_;
    }
    changed_.notify_all();
}

void TaskPool::wait() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return unfinished_ == 0; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

bool TaskPool::run_one_offer(std::unique_lock<std::mutex>& lock) {
    while (!offers_.empty()) {
        const std::shared_ptr<Offer> o = offers_.front();
        if (o->closed || o->takers_left == 0) {
            offers_.pop_front();
            continue;
        }
        if (--o->takers_left == 0) offers_.pop_front();
        ++o->running;
        lock.unlock();
        const std::exception_ptr error = call_catching(*o->loop);
        lock.lock();
        if (error && !o->error) o->error = error;
        --o->running;
        changed_.notify_all();
        return true;
    }
    return false;
}

void TaskPool::share(unsigned helpers, const std::function<void()>& claim_loop) {
    auto o = std::make_shared<Offer>();
    o->loop = &claim_loop;
    o->takers_left = helpers;
    if (helpers > 0) {
        {
            std::lock_guard<std::mutex> g(mutex_);
            offers_.push_back(o);
        }
        changed_.notify_all();
    }
    const std::exception_ptr own = call_catching(claim_loop);
    std::unique_lock<std::mutex> lock(mutex_);
    o->closed = true;
    offers_.erase(std::remove(offers_.begin(), offers_.end(), o), offers_.end());
    // Wait for the helpers still in claim_loop, doing other work meanwhile, so that no core idles (see the header).
    while (o->running > 0)
        if (!run_one_offer(lock) && !run_one_task(lock)) changed_.wait(lock);
    if (own) std::rethrow_exception(own);
    if (o->error) std::rethrow_exception(o->error);
}

bool TaskPool::run_one_task(std::unique_lock<std::mutex>& lock) {
    if (tasks_.empty()) return false;
    std::function<void()> task = std::move(tasks_.front());
    tasks_.pop_front();
    lock.unlock();
    const std::exception_ptr error = call_catching(task);
    task = nullptr;  // its captures go before the task counts as finished
    lock.lock();
    if (error && !error_) error_ = error;
    --unfinished_;
    changed_.notify_all();
    return true;
}

void TaskPool::work() {
    g_current = this;
    if (on_worker_start_) on_worker_start_();
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        if (run_one_offer(lock) || run_one_task(lock)) continue;
        if (stopping_) return;
        changed_.wait(lock);
    }
}

} // namespace shockdem
