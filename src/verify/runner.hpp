#pragma once
// Runs the registered verification cases (all, or those whose id contains a pattern) and collects rows.
#include "verify/check.hpp"

#include <array>
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace shockdem::verify {

struct CaseResult {
    Case info;
    std::vector<CheckRow> rows;
    std::vector<Figure> figures;
    std::vector<DataTable> tables;
    // Wall time from its start to its end. With jobs > 1 the case shares the cores, may wait for a run another case
    // is computing, and its thread may run other cases while it waits for its own runs: --jobs 1 times it alone.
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

struct RunOptions {
    bool quick = false;
    std::string only;  // empty runs all; otherwise a case runs if its id contains any of the comma-separated patterns
    // Cases run at once, on a TaskPool (core/task_pool.hpp) of this many workers; the runs a case starts through
    // run::for_each_in_parallel share the same workers. The costliest cases (Case::cost) start first. The rows, and
    // every number in them, are the same for any value: results are kept in registration order and every case is
    // deterministic (shared runs are computed once, whichever case asks first).
    unsigned jobs = 1;
    std::function<void()> on_worker_start;  // runs first on each worker (its OpenMP thread count)
    std::ostream* progress = nullptr;        // progress lines (verify/suite_progress.hpp); nullptr: none
};

RunSummary run_cases(const std::vector<Case>& cases, const RunOptions& options);
// One worker, no progress lines.
RunSummary run_cases(const std::vector<Case>& cases, bool quick, const std::string& only);

} // namespace shockdem::verify
