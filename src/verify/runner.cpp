#include "verify/runner.hpp"

#include <chrono>
#include <exception>
#include <fmt/format.h>
#include <sstream>

namespace shockdem::verify {
namespace {

bool selected(const std::string& id, const std::string& only) {
    if (only.empty()) return true;
    std::stringstream ss(only);
    std::string pattern;
    while (std::getline(ss, pattern, ','))
        if (!pattern.empty() && id.find(pattern) != std::string::npos) return true;
    return false;
}

} // namespace

RunSummary run_cases(const std::vector<Case>& cases, bool quick, const std::string& only) {
    RunSummary s;
    for (const auto& c : cases) {
        if (!selected(c.id, only)) continue;
        CaseContext ctx(c.id, quick);
        const auto t0 = std::chrono::steady_clock::now();
        try {
            c.run(ctx);
        } catch (const std::exception& e) {
            ctx.fail_with_error(e.what());
        }
        // A case that measured nothing has verified nothing.
        if (ctx.rows().empty()) ctx.fail_with_error("case recorded no checks");
        const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        CaseResult r{c, ctx.rows(), ctx.figures(), ctx.tables(), secs};
        for (const auto& row : r.rows) {
            if (row.verdict == Verdict::Pass) {
                ++s.passed;
                ++s.passed_by_basis[static_cast<std::size_t>(row.basis)];
            }
            else if (row.verdict == Verdict::Fail) ++s.failed;
            else ++s.reported;
        }
        s.cases.push_back(std::move(r));
    }
    return s;
}

int RunSummary::validation_passed() const {
    int n = 0;
    for (Basis b : kValidationBases) n += passed_with(b);
    return n;
}

std::string RunSummary::summary_line() const {
    std::string by;
    for (Basis b : kValidationBases) by += fmt::format("{}{} {}", by.empty() ? "" : ", ", basis_name(b), passed_with(b));
    return fmt::format("{} cases; {} validation PASS ({}); {} consistency PASS (round trips, identities, calibration "
                       "targets: regression guards, not validation); {} FAIL; {} REPORT (study)",
                       cases.size(), validation_passed(), by, passed_with(Basis::Consistency), failed, reported);
}

} // namespace shockdem::verify
