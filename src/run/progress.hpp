#pragma once
// The progress line on stderr of a long run: percent, simulated time, particle-steps per second, ETA.
// Silent for runs shorter than `every_s` (the first line appears after that long) and with quiet = true.
#include <chrono>
#include <functional>
#include <string>
#include <cstdint>
#include <iosfwd>

namespace shockdem::run {

class ProgressReporter {
public:
    ProgressReporter(std::int64_t first_step, std::int64_t total_steps, std::size_t particles, double every_s, bool quiet,
                     std::ostream& out);
    void update(std::int64_t step, double time_s);
    // Extra text at the end of each progress line (e.g. the transformed fraction).
    void set_extra(std::function<std::string()> extra) { extra_ = std::move(extra); }
    // A closing line with the average rate, only if a progress line was printed.
    void finish(std::int64_t step, double time_s);
    double elapsed_s() const;
    double particle_steps_per_s(std::int64_t step) const;

private:
    using clock = std::chrono::steady_clock;
    std::int64_t first_, total_;
    std::size_t particles_;
    double every_s_;
    bool quiet_;
    std::ostream& out_;
    clock::time_point start_, last_;
    bool printed_ = false;
    std::function<std::string()> extra_;
};

} // namespace shockdem::run
