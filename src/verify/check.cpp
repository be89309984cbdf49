#include "verify/check.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::verify {

const char* verdict_name(Verdict v) {
    switch (v) {
    case Verdict::Pass: return "PASS";
    case Verdict::Fail: return "FAIL";
    case Verdict::Report: return "REPORT";
    }
    return "?";
}

std::string format_tolerance(const CheckRow& r) {
    if (r.verdict == Verdict::Report) return "-";
    if (r.tolerance.relative) return fmt::format("{:.3g} %", 100.0 * r.tolerance.value);
    return fmt::format("±{:.3g}", r.tolerance.value);
}

void CaseContext::check(const std::string& id, const std::string& quantity, double measured, double reference,
                        Tolerance tol, const std::string& unit, const std::string& note) {
    const double allowed = tol.relative ? tol.value * std::abs(reference) : tol.value;
    // A NaN measured value must fail, so the comparison is written to be false for NaN.
    const bool ok = std::abs(measured - reference) <= allowed;
    rows_.push_back({case_id_, case_id_ + "/" + id, quantity, measured, reference, tol, unit,
                     ok ? Verdict::Pass : Verdict::Fail, note});
}

void CaseContext::report(const std::string& id, const std::string& quantity, double measured, double study_value,
                         const std::string& unit, const std::string& note) {
    rows_.push_back({case_id_, case_id_ + "/" + id, quantity, measured, study_value, {}, unit, Verdict::Report, note});
}

void CaseContext::fail_with_error(const std::string& message) {
    rows_.push_back({case_id_, case_id_ + "/error", "case raised an error", NAN, NAN, {}, "", Verdict::Fail, message});
}

} // namespace shockdem::verify
