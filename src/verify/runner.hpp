#pragma once
// Runs the registered verification cases (all, or those whose id contains a pattern) and collects rows.
#include "verify/check.hpp"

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
    int passed = 0, failed = 0, reported = 0;
};

// `only`: empty runs all; otherwise a case runs if its id contains any of the comma-separated patterns.
RunSummary run_cases(const std::vector<Case>& cases, bool quick, const std::string& only);

} // namespace shockdem::verify
