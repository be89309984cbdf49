#include "verify/check.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace shockdem::verify {

const char* verdict_name(Verdict v) {
    switch (v) {
    case Verdict::Pass: return "PASS";
    case Verdict::Fail: return "FAIL";
    case Verdict::Report: return "REPORT";
    }
    return "?";
}

const char* basis_name(Basis b) {
    switch (b) {
    case Basis::Analytic: return "analytic";
    case Basis::Independent: return "independent";
    case Basis::Conservation: return "conservation";
    case Basis::Convergence: return "convergence";
    case Basis::Experiment: return "experiment";
    case Basis::Consistency: return "consistency";
    case Basis::Study: return "study";
    case Basis::None: return "-";
    }
    return "?";
}

std::string format_tolerance(const CheckRow& r) {
    // A REPORT row has no tolerance; its column shows the deviation from the statement instead.
    if (r.verdict == Verdict::Report)
        return r.reference != 0.0 && std::isfinite(r.measured) && std::isfinite(r.reference)
                   ? fmt::format("(dev {:+.3g} %)", 100.0 * (r.measured - r.reference) / std::abs(r.reference))
                   : "-";
    if (!std::isfinite(r.reference)) return "-";  // an error row: nothing was compared
    if (r.tolerance.relative) return fmt::format("{:.3g} %", 100.0 * r.tolerance.value);
    return fmt::format("±{:.3g}", r.tolerance.value);
}

void CaseContext::check(Basis basis, const std::string& id, const std::string& quantity, double measured,
                        double reference, Tolerance tol, const std::string& unit, const std::string& note) {
    if (basis == Basis::Study || basis == Basis::None)
        throw std::logic_error(fmt::format("{}/{}: a PASS/FAIL row needs a reference basis, not '{}'", case_id_, id,
                                           basis_name(basis)));
    const double allowed = tol.relative ? tol.value * std::abs(reference) : tol.value;
    // A NaN measured value must fail, so the comparison is written to be false for NaN.
    const bool ok = std::abs(measured - reference) <= allowed;
    rows_.push_back({case_id_, case_id_ + "/" + id, quantity, measured, reference, tol, unit,
                     ok ? Verdict::Pass : Verdict::Fail, basis, note});
}

void CaseContext::report(const std::string& id, const std::string& quantity, double measured, double study_value,
                         const std::string& unit, const std::string& note) {
    rows_.push_back(
        {case_id_, case_id_ + "/" + id, quantity, measured, study_value, {}, unit, Verdict::Report, Basis::Study, note});
}

void CaseContext::fail_with_error(const std::string& message) {
    rows_.push_back(
        {case_id_, case_id_ + "/error", "case raised an error", NAN, NAN, {}, "", Verdict::Fail, Basis::None, message});
}

void CaseContext::fail_missing_reference(Basis basis, const std::string& id, const std::string& message) {
    rows_.push_back({case_id_, case_id_ + "/" + id, "reference data could not be read", NAN, NAN, {}, "", Verdict::Fail,
                     basis, message});
}

} // namespace shockdem::verify
