#include "verify/suite_progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <ostream>

namespace shockdem::verify {
namespace {
constexpr double kPriorWeight_s = 20.0;  // P: how long the declared speed weighs as if measured
} // namespace

std::string format_duration(double seconds) {
    if (!(seconds > 0.0) || !std::isfinite(seconds)) return "0:00";
    const auto s = static_cast<long long>(seconds);
    if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
    return fmt::format("{}:{:02}", s / 60, s % 60);
}

SuiteProgress::SuiteProgress(std::ostream& out, std::vector<std::string> ids, std::vector<double> costs,
                                   unsigned cores, std::function<double()> clock)
    : out_(out), ids_(std::move(ids)), costs_(std::move(costs)), done_fraction_(costs_.size(), 0.0),
      cores_(std::max(1u, cores)), clock_(std::move(clock)) {
    for (double c : costs_) total_cost_ += std::max(0.0, c);
    if (!clock_) {
        const auto t0 = std::chrono::steady_clock::now();
        clock_ = [t0] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
    }
}

double SuiteProgress::eta_locked(double t) const {
    double done = 0.0;
    for (std::size_t k = 0; k < costs_.size(); ++k) done += std::max(0.0, costs_[k]) * done_fraction_[k];
    const double left = total_cost_ - done;
    if (!(left > 0.0)) return 0.0;
    const double rate = (done + kPriorWeight_s * cores_) / (std::max(0.0, t) + kPriorWeight_s);
    return left / rate;
}

double SuiteProgress::eta_s() const {
    std::lock_guard<std::mutex> g(mutex_);
    return eta_locked(clock_());
}

void SuiteProgress::line(const std::string& message) {
    const double t = clock_();
    const int width = static_cast<int>(std::to_string(ids_.size()).size());
    out_ << fmt::format("verify [{:>{}}/{}] {:>5} elapsed, ETA {:>5}  {}\n", finished_, width, ids_.size(),
                        format_duration(t), format_duration(eta_locked(t)), message);
    out_.flush();
}

void SuiteProgress::started(std::size_t k) {
    if (costs_[k] < kLongCase_s) return;
    std::lock_guard<std::mutex> g(mutex_);
    line(fmt::format("{} started (~{:.0f} s of one core)", ids_[k], costs_[k]));
}

void SuiteProgress::step(std::size_t k, std::size_t done, std::size_t total, const std::string& what) {
    std::lock_guard<std::mutex> g(mutex_);
    if (total > 0) done_fraction_[k] = std::clamp(static_cast<double>(done) / static_cast<double>(total), 0.0, 1.0);
    line(fmt::format("{}: {} ({}/{})", ids_[k], what, done, total));
}

void SuiteProgress::finished(std::size_t k, double seconds, int failed_rows) {
    std::lock_guard<std::mutex> g(mutex_);
    done_fraction_[k] = 1.0;
    ++finished_;
    line(fmt::format("{} done in {:.1f} s{}", ids_[k], seconds,
                     failed_rows > 0 ? fmt::format(", {} FAIL", failed_rows) : std::string()));
}

} // namespace shockdem::verify
