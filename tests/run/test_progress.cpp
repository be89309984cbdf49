// The progress line of `shockdem run` (src/run/progress.hpp): content, silence when quiet or short.
#include "run/progress.hpp"
#include "run/runner.hpp"

#include <catch2/catch.hpp>
#include <sstream>

using shockdem::run::ProgressReporter;

TEST_CASE("progress lines carry percent, simulated time, rate and ETA", "[run][progress]") {
    std::ostringstream out;
    ProgressReporter p(0, 1000, 5000, 0.0, false, out);  // every_s = 0: a line per update
    p.update(250, 0.5e-6);
    const std::string line = out.str();
    CHECK_THAT(line, Catch::Contains(" 25.0%"));
    CHECK_THAT(line, Catch::Contains("t = 0.5 us"));
    CHECK_THAT(line, Catch::Contains("step 250/1000"));
    CHECK_THAT(line, Catch::Contains("M particle-steps/s"));
    CHECK_THAT(line, Catch::Contains("ETA"));
    p.finish(1000, 2e-6);
    CHECK_THAT(out.str(), Catch::Contains("run: done, t = 2 us, 1000 steps"));
}

TEST_CASE("no progress output when quiet or before the first interval", "[run][progress]") {
    std::ostringstream quiet, short_run;
    ProgressReporter q(0, 10, 10, 0.0, true, quiet);
    q.update(5, 1e-9);
    q.finish(10, 2e-9);
    CHECK(quiet.str().empty());
    ProgressReporter s(0, 10, 10, 3600.0, false, short_run);  // a run shorter than the interval prints nothing
    s.update(5, 1e-9);
    s.finish(10, 2e-9);
    CHECK(short_run.str().empty());
}
