#include "verify/check.hpp"
#include "verify/runner.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

using namespace shockdem::verify;

TEST_CASE("checks pass within tolerance and fail outside, NaN fails", "[verify]") {
    CaseContext c("x", false);
    c.check("a", "q", 1.004, 1.0, Tolerance::absolute(0.005), "u");
    c.check("b", "q", 1.006, 1.0, Tolerance::absolute(0.005), "u");
    c.check("c", "q", 101.0, 100.0, Tolerance::relative_to_reference(0.02), "u");
    c.check("d", "q", NAN, 1.0, Tolerance::absolute(1e9), "u");
    c.report("e", "q", 13.06, 13.37, "GPa", "not reproduced");
    REQUIRE(c.rows().size() == 5);
    CHECK(c.rows()[0].verdict == Verdict::Pass);
    CHECK(c.rows()[1].verdict == Verdict::Fail);
    CHECK(c.rows()[2].verdict == Verdict::Pass);
    CHECK(c.rows()[3].verdict == Verdict::Fail);
    CHECK(c.rows()[4].verdict == Verdict::Report);
    CHECK(c.rows()[0].id == "x/a");
}

TEST_CASE("a case that throws becomes a FAIL row; selection by pattern", "[verify]") {
    std::vector<Case> cases{{"thermo.a", "t", [](CaseContext& c) { c.check("ok", "q", 1, 1, Tolerance::absolute(0), ""); }},
                            {"kinetics.b", "t", [](CaseContext&) { throw std::runtime_error("boom"); }}};
    const auto all = run_cases(cases, false, "");
    CHECK(all.passed == 1);
    CHECK(all.failed == 1);
    CHECK(all.cases[1].rows[0].note == "boom");
    const auto only = run_cases(cases, false, "thermo");
    CHECK(only.cases.size() == 1);
}

TEST_CASE("a case that records no row fails", "[verify]") {
    std::vector<Case> cases{{"empty", "t", [](CaseContext&) {}}};
    CHECK(run_cases(cases, false, "").failed == 1);
}
