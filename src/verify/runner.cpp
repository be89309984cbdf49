#include "verify/runner.hpp"

#include "core/task_pool.hpp"
#include "verify/suite_progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>
#include <thread>
#include <utility>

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

CaseResult run_one(const Case& c, bool quick, ProgressSink sink) {
    CaseContext ctx(c.id, quick, std::move(sink));
    const auto t0 = std::chrono::steady_clock::now();
    try {
        c.run(ctx);
    } catch (const std::exception& e) {
        ctx.fail_with_error(e.what());
    }
    // A case that measured nothing has verified nothing.
    if (ctx.rows().empty()) ctx.fail_with_error("case recorded no checks");
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return CaseResult{c, ctx.rows(), ctx.figures(), ctx.tables(), secs};
}

int failed_rows(const CaseResult& r) {
    return static_cast<int>(
        std::count_if(r.rows.begin(), r.rows.end(), [](const CheckRow& row) { return row.verdict == Verdict::Fail; }));
}

} // namespace

RunSummary run_cases(const std::vector<Case>& cases, const RunOptions& o) {
    std::vector<const Case*> picked;
    for (const auto& c : cases)
        if (selected(c.id, o.only)) picked.push_back(&c);
    // Costliest first, so that the longest case does not start last and leave the other cores idle at the end;
    // registration order among equal costs.
    std::vector<std::size_t> order(picked.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const auto cost = [&](std::size_t k) { return picked[k]->cost.at(o.quick); };
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return cost(a) > cost(b); });
    const unsigned jobs = std::max(1u, o.jobs);
    std::unique_ptr<SuiteProgress> progress;
    if (o.progress) {
        std::vector<std::string> ids;
        std::vector<double> costs;
        for (const Case* c : picked) {
            ids.push_back(c->id);
            costs.push_back(c->cost.at(o.quick));
        }
        const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
        progress =
            std::make_unique<SuiteProgress>(*o.progress, std::move(ids), std::move(costs), std::min(jobs, cores));
    }
    std::vector<CaseResult> results(picked.size());
    {
        TaskPool pool(jobs, o.on_worker_start);
        for (std::size_t k : order)
            pool.submit([&, k] {
                ProgressSink sink;
                if (progress) {
                    progress->started(k);
                    sink = [&progress, k](std::size_t done, std::size_t total, const std::string& what) {
                        progress->step(k, done, total, what);
                    };
                }
                results[k] = run_one(*picked[k], o.quick, std::move(sink));
                if (progress) progress->finished(k, results[k].seconds, failed_rows(results[k]));
            });
        pool.wait();
    }
    RunSummary s;
    for (auto& r : results) {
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

RunSummary run_cases(const std::vector<Case>& cases, bool quick, const std::string& only) {
    RunOptions o;
    o.quick = quick;
    o.only = only;
    return run_cases(cases, o);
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
