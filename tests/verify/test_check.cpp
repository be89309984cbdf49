#include "verify/check.hpp"
#include "verify/runner.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

using namespace shockdem::verify;

TEST_CASE("checks pass within tolerance and fail outside, NaN fails", "[verify]") {
    CaseContext c("x", false);
    c.check(Basis::Analytic, "a", "q", 1.004, 1.0, Tolerance::absolute(0.005), "u");
    c.check(Basis::Analytic, "b", "q", 1.006, 1.0, Tolerance::absolute(0.005), "u");
    c.check(Basis::Independent, "c", "q", 101.0, 100.0, Tolerance::relative_to_reference(0.02), "u");
    c.check(Basis::Conservation, "d", "q", NAN, 1.0, Tolerance::absolute(1e9), "u");
    c.report("e", "q", 13.06, 13.37, "GPa", "not reproduced");
    REQUIRE(c.rows().size() == 5);
    CHECK(c.rows()[0].verdict == Verdict::Pass);
    CHECK(c.rows()[1].verdict == Verdict::Fail);
    CHECK(c.rows()[2].verdict == Verdict::Pass);
    CHECK(c.rows()[3].verdict == Verdict::Fail);
    CHECK(c.rows()[4].verdict == Verdict::Report);
    CHECK(c.rows()[0].id == "x/a");
    CHECK(c.rows()[2].basis == Basis::Independent);
    CHECK(c.rows()[4].basis == Basis::Study);  // every REPORT row is a study row
}

TEST_CASE("a PASS/FAIL row needs a reference basis, REPORT rows show their deviation in %", "[verify]") {
    CaseContext c("x", false);
    CHECK_THROWS_AS(c.check(Basis::Study, "a", "q", 1, 1, Tolerance::absolute(0), ""), std::logic_error);
    CHECK_THROWS_AS(c.check(Basis::None, "a", "q", 1, 1, Tolerance::absolute(0), ""), std::logic_error);
    c.report("r", "q", 13.06, 13.37, "GPa", "");
    // (13.06 - 13.37) / 13.37 = -2.3186 %, printed to 3 significant digits.
    CHECK(format_tolerance(c.rows()[0]) == "(dev -2.32 %)");
    c.report("zero", "q", 0.1, 0.0, "GPa", "");
    CHECK(format_tolerance(c.rows()[1]) == "-");  // no relative deviation from 0
}

TEST_CASE("the summary counts PASS by basis and keeps consistency apart from validation", "[verify]") {
    std::vector<Case> cases{{"a", "t", [](CaseContext& c) {
                                 c.check(Basis::Analytic, "1", "q", 1.5, 1.5, Tolerance::absolute(0), "");
                                 c.check(Basis::Independent, "2", "q", 2.5, 2.5, Tolerance::absolute(0), "");
                                 c.check(Basis::Independent, "3", "q", 3.5, 3.5, Tolerance::absolute(0), "");
                                 c.check(Basis::Consistency, "4", "q", 4.5, 4.5, Tolerance::absolute(0), "");
                                 c.check(Basis::Experiment, "5", "q", 5.5, 1.0, Tolerance::absolute(0), "");  // fails
                                 c.report("6", "q", 1.0, 2.0, "", "");
                             }}};
    const auto s = run_cases(cases, false, "");
    CHECK(s.passed == 4);
    CHECK(s.validation_passed() == 3);
    CHECK(s.passed_with(Basis::Independent) == 2);
    CHECK(s.passed_with(Basis::Consistency) == 1);
    CHECK(s.passed_with(Basis::Experiment) == 0);
    CHECK(s.failed == 1);
    CHECK(s.reported == 1);
    CHECK(s.summary_line().rfind("1 cases; 3 validation PASS (analytic 1, independent 2, conservation 0, convergence 0, "
                                 "experiment 0); 1 consistency PASS", 0) == 0);
    CHECK_THAT(s.summary_line(), Catch::EndsWith("; 1 FAIL; 1 REPORT (study)"));
}

TEST_CASE("a PASS row repeating another's measured and reference values is flagged as a FAIL", "[verify]") {
    const auto row = [](CaseContext& c) { c.check(Basis::Analytic, "us", "q", 4.838, 4.84, Tolerance::absolute(0.01), ""); };
    std::vector<Case> cases{{"a", "t", row}, {"b", "t", row}};
    const auto s = run_cases(cases, false, "");
    CHECK(s.failed == 1);
    REQUIRE(s.cases[1].rows.size() == 2);
    CHECK_THAT(s.cases[1].rows[1].note, Catch::Contains("b/us repeats a/us"));
    // Integers (counts) and zero references recur legitimately.
    const auto count = [](CaseContext& c) { c.check(Basis::Analytic, "waves", "q", 2.0, 2.0, Tolerance::absolute(0), ""); };
    std::vector<Case> counts{{"a", "t", count}, {"b", "t", count}};
    CHECK(run_cases(counts, false, "").failed == 0);
}

TEST_CASE("a case that throws becomes a FAIL row, selection by pattern", "[verify]") {
    std::vector<Case> cases{
        {"thermo.a", "t", [](CaseContext& c) { c.check(Basis::Analytic, "ok", "q", 1, 1, Tolerance::absolute(0), ""); }},
        {"kinetics.b", "t", [](CaseContext&) { throw std::runtime_error("boom"); }}};
    const auto all = run_cases(cases, false, "");
    CHECK(all.passed == 1);
    CHECK(all.failed == 1);
    CHECK(all.cases[1].rows[0].note == "boom");
    CHECK(all.cases[1].rows[0].basis == Basis::None);
    const auto only = run_cases(cases, false, "thermo");
    CHECK(only.cases.size() == 1);
}

TEST_CASE("a case that records no row fails, a missing reference is a FAIL row with its basis", "[verify]") {
    std::vector<Case> cases{{"empty", "t", [](CaseContext&) {}}};
    CHECK(run_cases(cases, false, "").failed == 1);
    CaseContext c("x", false);
    c.fail_missing_reference(Basis::Experiment, "data", "data/x.csv: cannot open");
    REQUIRE(c.rows().size() == 1);
    CHECK(c.rows()[0].verdict == Verdict::Fail);
    CHECK(c.rows()[0].basis == Basis::Experiment);
}
