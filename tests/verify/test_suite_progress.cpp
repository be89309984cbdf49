// The progress lines of shockdem verify (verify/suite_progress.hpp) and the suite's schedule (verify/runner.hpp):
// the line format, the ETA arithmetic, start lines for long cases only, the steps a case reports; with several
// jobs the same rows in registration order, costliest cases started first.
#include "verification/registry.hpp"
#include "verify/runner.hpp"
#include "verify/suite_progress.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

using namespace shockdem::verify;

TEST_CASE("durations print as m:ss or h:mm:ss, rounded down", "[verify][progress]") {
    CHECK(format_duration(0.0) == "0:00");
    CHECK(format_duration(59.9) == "0:59");
    CHECK(format_duration(61.0) == "1:01");
    CHECK(format_duration(3725.0) == "1:02:05");
    CHECK(format_duration(-3.0) == "0:00");
    CHECK(format_duration(NAN) == "0:00");
}

TEST_CASE("suite progress: one line per finished case, start lines for long cases, steps, ETA", "[verify][progress]") {
    std::ostringstream out;
    double t = 0.0;
    // Declared costs 100 s and 1 s of one core, 2 cores.
    SuiteProgress p(out, {"a.long", "b.short"}, {100.0, 1.0}, 2, [&t] { return t; });
    // ETA = (W - D) / R with R = (D + 20 s x 2) / (t + 20 s).
    // t = 0: R = 2, ETA = 101 / 2 = 50.5 s.
    p.started(0);
    p.started(1);  // below SuiteProgress::kLongCase_s: no line
    CHECK(p.eta_s() == Approx(50.5));
    t = 10.0;
    p.finished(1, 10.0, 0);
    // D = 1: R = 41 / 30, ETA = 100 x 30 / 41 = 73.2 s.
    CHECK(p.eta_s() == Approx(100.0 * 30.0 / 41.0));
    t = 40.0;
    p.step(0, 1, 2, "run x done");
    // D = 1 + 50: R = 91 / 60, ETA = 50 x 60 / 91 = 33.0 s.
    CHECK(p.eta_s() == Approx(50.0 * 60.0 / 91.0));
    t = 90.0;
    p.finished(0, 90.0, 2);
    CHECK(p.eta_s() == 0.0);
    CHECK(out.str() == "verify [0/2]  0:00 elapsed, ETA  0:50  a.long started (~100 s of one core)\n"
                       "verify [1/2]  0:10 elapsed, ETA  1:13  b.short done in 10.0 s\n"
                       "verify [1/2]  0:40 elapsed, ETA  0:32  a.long: run x done (1/2)\n"
                       "verify [2/2]  1:30 elapsed, ETA  0:00  a.long done in 90.0 s, 2 FAIL\n");
}

TEST_CASE("suite progress: the counter is as wide as the total", "[verify][progress]") {
    std::ostringstream out;
    std::vector<std::string> ids;
    for (int k = 0; k < 12; ++k) ids.push_back(fmt::format("c{}", k));
    SuiteProgress p(out, ids, std::vector<double>(12, 1.0), 1, [] { return 5.0; });
    p.finished(3, 0.31, 0);
    CHECK(out.str().rfind("verify [ 1/12]  0:05 elapsed, ETA ", 0) == 0);
    CHECK_THAT(out.str(), Catch::EndsWith("  c3 done in 0.3 s\n"));
}

namespace {

// Three cases of different declared cost; each records when it started and one row.
std::vector<Case> scheduled_cases(std::vector<std::string>& started, std::mutex& lock) {
    auto make = [&](const std::string& id, double value, double cost) {
        return Case{id, "t",
                    [&started, &lock, id, value](CaseContext& c) {
                        {
                            std::lock_guard<std::mutex> g(lock);
                            started.push_back(id);
                        }
                        c.progress(1, 1, "halfway");
                        c.check(Basis::Analytic, "v", "q", value, value, Tolerance::absolute(0), "");
                    },
                    Cost{cost, cost}};
    };
    return {make("a", 1.5, 1.0), make("b", 2.5, 50.0), make("c", 3.5, 10.0)};
}

} // namespace

TEST_CASE("run_cases: costliest first, rows in registration order, the same for any number of jobs", "[verify][progress]") {
    std::vector<std::string> started;
    std::mutex lock;
    const auto cases = scheduled_cases(started, lock);
    RunOptions serial;
    const RunSummary one = run_cases(cases, serial);
    CHECK(started == std::vector<std::string>{"b", "c", "a"});
    REQUIRE(one.cases.size() == 3);
    CHECK(one.cases[0].info.id == "a");
    CHECK(one.cases[2].info.id == "c");

    RunOptions parallel;
    parallel.jobs = 3;
    std::ostringstream lines;
    parallel.progress = &lines;
    const RunSummary three = run_cases(cases, parallel);
    REQUIRE(three.cases.size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(three.cases[k].info.id == one.cases[k].info.id);
        REQUIRE(three.cases[k].rows.size() == one.cases[k].rows.size());
        CHECK(three.cases[k].rows[0].id == one.cases[k].rows[0].id);
        CHECK(three.cases[k].rows[0].measured == one.cases[k].rows[0].measured);
    }
    CHECK(three.summary_line() == one.summary_line());
    // Lines: b started (cost 50) and c started (cost 10), three steps, three finishes.
    const std::string text = lines.str();
    CHECK_THAT(text, Catch::Contains("b started (~50 s of one core)"));
    CHECK_THAT(text, Catch::Contains("c started (~10 s of one core)"));
    CHECK_THAT(text, !Catch::Contains("a started"));
    CHECK_THAT(text, Catch::Contains("a: halfway (1/1)"));
    CHECK_THAT(text, Catch::Contains("]  0:00 elapsed, ETA "));
    int n = 0;
    for (char ch : text) n += ch == '\n';
    CHECK(n == 8);
    CHECK_THAT(text, Catch::Contains("verify [3/3] "));
}

// The schedule and the ETA need every case's cost; a case registered without one would start last and count as free.
TEST_CASE("every registered verification case declares its cost at both sizes", "[verify][progress]") {
    const auto cases = shockdem::verification::all_cases();
    REQUIRE(cases.size() > 30);
    for (const auto& c : cases) {
        INFO(c.id);
        CHECK(c.cost.quick_s > 0.0);
        CHECK(c.cost.full_s >= c.cost.quick_s);
    }
}
