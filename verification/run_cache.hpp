#pragma once
// A computation shared by several verification cases (an impact run, a polycrystal study), done once per key
// while the cases run concurrently (shockdem verify --jobs): the first case to ask computes it, a case asking
// meanwhile waits for that result instead of computing it again. A computation that throws is not retried: every
// case that asks gets the same exception (the same message the first one got).
//
// A computation must not ask the cache for anything itself (it would wait for itself), nor run loops on the task
// pool (core/task_pool.hpp): a thread waiting for its loop's helpers may start a case that waits here for the very
// entry it holds. The computations cached here are single runs.
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace shockdem::verification {

template <class Key, class Value>
class RunCache {
public:
    // The value for `key`, computed by `compute()` (returning a Value) if nobody has asked for it before. The
    // reference stays valid for the life of the cache.
    template <class Compute>
    const Value& get(const Key& key, Compute&& compute) {
        std::promise<std::shared_ptr<const Value>> mine;
        std::shared_future<std::shared_ptr<const Value>> result;
        bool first = false;
        {
            std::lock_guard<std::mutex> g(mutex_);
            auto it = entries_.find(key);
            if (it == entries_.end()) {
                it = entries_.emplace(key, mine.get_future().share()).first;
                first = true;
            }
            result = it->second;
        }
        if (first) {
            try {
                mine.set_value(std::make_shared<const Value>(std::forward<Compute>(compute)()));
            } catch (...) {
                mine.set_exception(std::current_exception());
            }
        }
        return *result.get();
    }

private:
    std::mutex mutex_;
    std::map<Key, std::shared_future<std::shared_ptr<const Value>>> entries_;
};

} // namespace shockdem::verification
