#pragma once
// Runs the registered verification cases (all, or those whose id contains a pattern) and collects rows.
#include "verify/check.hpp"

#include <array>
#include <string>
#include <vector>

namespace shockdem::verify {

struct CaseResult {
    Case info;
    std::vector<CheckRow> rows;
    std::vector<Figure> figures;
    std::vector<DataTable> tables;
    double seconds = 0.0;
};

struct RunSummary {
    std::vector<CaseResult> cases;
    int passed = 0, failed = 0, reported = 0;  // passed: every PASS row, validation and consistency
    std::array<int, kBasisCount> passed_by_basis{};

    int passed_with(Basis b) const { return passed_by_basis[static_cast<std::size_t>(b)]; }
    int validation_passed() const;  // PASS rows of the validation bases (kValidationBases)
    // "N cases; V validation PASS (analytic a, ...); C consistency PASS (...); F FAIL; R REPORT (study)"
    std::string summary_line() const;
};

// `only`: empty runs all; otherwise a case runs if its id contains any of the comma-separated patterns.
RunSummary run_cases(const std::vector<Case>& cases, bool quick, const std::string& only);

} // namespace shockdem::verify
