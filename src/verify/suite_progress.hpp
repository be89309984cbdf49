#pragma once
// What `shockdem verify` writes on stderr while it runs, so that a suite of several minutes does not look hung: a
// line when a long case starts, a line when any case finishes, and the steps a long case reports through
// CaseContext::progress (e.g. the runs of a study). Each line starts with the finished cases of the total, the
// wall time since the start and the estimated time left:
//   verify [ 0/35]  1:12 elapsed, ETA  3:41  poly.study: poly_coarse order 1 seed 2 done (3/15)
//   verify [ 4/35]  3:05 elapsed, ETA  1:02  transition.wave_count done in 4.6 s
//
// The estimate. Each case declares a rough cost (Case::cost: seconds of one core of the reference machine).
// W = the costs of the selected cases; D = the costs of the finished cases plus, for a running case that has
// reported k of n steps, k/n of its cost. The throughput, cost-seconds done per wall second, is taken as
//   R = (D + P c) / (t + P),  c = the cores the suite keeps busy, P = 20 s,
// i.e. the declared speed of c cores until the suite has run for a while, then the speed measured here (which
// also absorbs costs gone stale, a loaded machine or a faster one); ETA = (W - D) / R. It ignores the tail, where
// fewer cases are left than cores, so the last stretch can take longer than announced.
#include "verify/check.hpp"

#include <cstddef>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>
#include <vector>

namespace shockdem::verify {

class SuiteProgress {
public:
    // `costs`: the declared cost of each selected case (Case::cost at the size run), indexed as the calls below;
    // `cores`: cases and runs running at once; `clock`: seconds since the start (default: a steady clock started
    // here; tests pass their own).
    SuiteProgress(std::ostream& out, std::vector<std::string> ids, std::vector<double> costs, unsigned cores,
                     std::function<double()> clock = {});

    // Cases whose declared cost is at least this get a line when they start.
    static constexpr double kLongCase_s = 5.0;

    void started(std::size_t k);
    void step(std::size_t k, std::size_t done, std::size_t total, const std::string& what);
    void finished(std::size_t k, double seconds, int failed_rows);
    // The estimated seconds left at the clock's current time.
    double eta_s() const;

private:
    double eta_locked(double t) const;
    void line(const std::string& message);  // with the lock held

    std::ostream& out_;
    std::vector<std::string> ids_;
    std::vector<double> costs_, done_fraction_;
    double total_cost_ = 0.0;
    unsigned cores_;
    std::function<double()> clock_;
    std::size_t finished_ = 0;
    mutable std::mutex mutex_;
};

// "m:ss" (or "h:mm:ss" from an hour), rounded down to the second; "0:00" for anything not positive or not finite.
std::string format_duration(double seconds);

} // namespace shockdem::verify
