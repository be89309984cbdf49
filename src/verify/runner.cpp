#include "verify/runner.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <utility>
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

// A PASS row that repeats another's measured and reference values bit for bit checks nothing the other does not
// (e.g. the same quantity compared with the same curve in two cases): it would inflate the PASS count. Exact
// integers (wave counts, flags) and zeros legitimately recur and are not compared.
void flag_duplicates(RunSummary& s) {
    std::map<std::pair<double, double>, std::string> seen;
    for (auto& c : s.cases)
        for (const auto& r : c.rows) {
            if (r.verdict != Verdict::Pass || r.measured == std::round(r.measured) || r.reference == 0.0) continue;
            const auto [it, fresh] = seen.emplace(std::pair{r.measured, r.reference}, r.id);
            if (fresh) continue;
            CaseContext dup(c.info.id, false);
            dup.fail_with_error(fmt::format("{} repeats {}: the same measured and reference values", r.id, it->second));
            c.rows.push_back(dup.rows().front());
            ++s.failed;
            break;  // one row per case is enough to turn the suite red and name the pair
        }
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
    flag_duplicates(s);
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
