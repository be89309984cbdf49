#include "run/progress.hpp"

#include <fmt/format.h>
#include <ostream>

namespace shockdem::run {

ProgressReporter::ProgressReporter(std::int64_t first_step, std::int64_t total_steps, std::size_t particles, double every_s,
                                   bool quiet, std::ostream& out)
    : first_(first_step), total_(total_steps), particles_(particles), every_s_(every_s), quiet_(quiet), out_(out),
      start_(clock::now()), last_(start_) {}

double ProgressReporter::elapsed_s() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

double ProgressReporter::particle_steps_per_s(std::int64_t step) const {
    const double e = elapsed_s();
    return e > 0 ? static_cast<double>(step - first_) * static_cast<double>(particles_) / e : 0.0;
}

void ProgressReporter::update(std::int64_t step, double time_s) {
    if (quiet_) return;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_).count() < every_s_) return;
    last_ = now;
    printed_ = true;
    const double rate = particle_steps_per_s(step);
    const double left = rate > 0 ? static_cast<double>(total_ - step) * static_cast<double>(particles_) / rate : 0.0;
    out_ << fmt::format("run: {:5.1f}%  t = {:.4g} us  step {}/{}  {:.3g} M particle-steps/s  ETA {:.0f} s{}\n",
                        100.0 * static_cast<double>(step) / static_cast<double>(total_), time_s * 1e6, step, total_,
                        rate * 1e-6, left, extra_ ? "  " + extra_() : std::string());
    out_.flush();
}

void ProgressReporter::finish(std::int64_t step, double time_s) {
    if (quiet_ || !printed_) return;
    out_ << fmt::format("run: done, t = {:.4g} us, {} steps in {:.1f} s, {:.3g} M particle-steps/s\n", time_s * 1e6,
                        step - first_, elapsed_s(), particle_steps_per_s(step) * 1e-6);
}

} // namespace shockdem::run
