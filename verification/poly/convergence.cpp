// poly.convergence: the study's polycrystal statements under refinement, through run::poly_convergence_study
// (`shockdem converge` on a polycrystal deck): the coarse model's grains filled with d = 9 and 4.5 um elements at
// Courant 0.1 with tau fixed at 9 ns (the model is the same in every run, so the changes are discretisation
// error), 3 seeds, first order, 700 m/s. Each statement's change from 9 to 4.5 um, paired by seed (the same grains
// at both d), against its seed spread at 4.5 um (run/poly_convergence.hpp, converge_statement).
//
// Rows: a `convergence` check where the statement is claimed converged at this size (the change no larger than the
// seed spread: refining moves the statement less than the choice of grains does; the tolerance is that spread, the
// definition of the claim, not a fitted number); a REPORT row with the numbers where it is not (measured: the value
// at 4.5 um; "study": the value at the study's 9 um, so the deviation says how far the study's resolution is off).
//
// Quick (the default test run): the CI box, 810 um x 135 um to 0.12 us (~6 coarse grains, ~1600 and ~6300
// elements; about 20 s on 2 cores). What it can show: that the machinery keeps the grains and the um-lengths while d
// changes (a box or a window that scaled with d would move every statement by far more than its spread) and which
// statements move less than the seed spread between 9 and 4.5 um at that size. What it cannot show: convergence of
// the study-size statements (the front runs ~0.4 mm here, 2.1 mm there; the quick spreads are 20-100 % of the
// means, so "within the spread" is a weak claim), an observed order (two diameters), or anything about 2.25 um.
// Full: the study's 3240 um x 540 um coarse model at the same two diameters (~25k and ~100k elements to 0.7 us; at
// today's step about 0.5 and 4.5 min per run on one idle core, ~10 min for the case on 2 cores), all REPORT rows
// until the full study (docs/results/poly-convergence/README.md) has said which statements converge.
#include "run/poly_convergence.hpp"
#include "verification/poly/poly_models.hpp"
#include "verification/registry.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <thread>

namespace shockdem::verification {
namespace {

constexpr double kSpeed = 700.0;  // the study's Fig. 6-8

// The statements claimed converged between 9 and 4.5 um at the quick size: those whose change was below half the
// seed spread when this case was written (a rerun after a round-off-level change of the stepper moves the
// statements by a fraction of their spread, so a claim at 0.7 of the spread would flip on noise; the numbers are in
// docs/convergence.md, "Polycrystals"): the boundary preference at the front (change 0.11 of the spread), the
// boundary enrichment of the first transformed elements (0.41) and the critical pressure (0.06). Not claimed: the
// irregularity growth (+77 %, twice the spread: 9 um under-resolves the front), the irregularity at the common
// distance (0.74 of the spread), and the raw boundary share of the first transformed elements, which is within its
// spread only because that spread is as large as the mean: boundary elements are a band one element wide, so their
// share falls with d by construction (30 %, 13 %, 7 % of the quick model at 9, 4.5, 2.25 um) and a check would pass
// for the wrong reason. Full size: none. The full study (docs/results/poly-convergence/coarse_order1, the same
// runs as this case's full size) has every 9 -> 4.5 um change above half its seed spread at 4.5 um: growth +0.020
// vs 0.011, irregularity at the common distance +41 vs 17 um, front preference +2.2 vs 2.3 (0.93: the margin rule
// keeps it out), raw share -0.18 vs 0.011, enrichment -0.27 vs 0.03, critical pressure +1.3 vs 0.3 GPa. What
// converges there does so between 4.5 and 2.25 um (growth, enrichment, critical pressure), beyond this case's size.
bool claimed_converged(run::PolyStatement s, bool quick) {
    if (!quick) return false;
    switch (s) {
    case run::PolyStatement::GbFrontPreference:
    case run::PolyStatement::GbEarlyEnrichment:
    case run::PolyStatement::CriticalPressure: return true;
    case run::PolyStatement::IrregularityGrowth:
    case run::PolyStatement::IrregularityAtCommon:
    case run::PolyStatement::GbShareEarly: break;
    }
    return false;
}

std::string ms(const analysis::MeanSpread& m, double f) { return fmt::format("{:.3g} ± {:.3g}", m.mean * f, m.spread * f); }

void run(verify::CaseContext& ctx) {
    const bool quick = ctx.quick();
    run::PolyConvergenceOptions opt;
    if (quick) opt.overrides = run::quick_poly_overrides();
    opt.impact_speed_m_s = kSpeed;
    opt.diameters_m = {9e-6, 4.5e-6};
    opt.tau_scaled = false;
    opt.tau_fixed = true;
    opt.seeds = 3;
    opt.orders = {1};
    opt.stop_at_free_end = true;  // the statements use no snapshot from there on
    opt.jobs = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
    opt.on_run_done = [&ctx](const run::Resolution& r, int, std::uint64_t seed, std::size_t done, std::size_t total,
                             double wall_s) {
        ctx.progress(done, total, fmt::format("d = {:g} um, seed {} done in {:.0f} s", r.diameter_m * 1e6, seed, wall_s));
    };
    const run::PolyConvergenceStudy st = run::poly_convergence_study(poly::deck_path("poly_coarse"), opt);
    if (st.sweeps.size() != 1 || st.sweeps[0].h.size() != 2) {
        ctx.fail_with_error(fmt::format("expected one diameter sweep over 2 diameters, got {} sweeps", st.sweeps.size()));
        return;
    }
    const run::PolySweep& sw = st.sweeps[0];
    const auto& coarse = st.rows[sw.rows[0]];
    const auto& fine = st.rows[sw.rows[1]];
    const std::string size = quick ? "810 um x 135 um (CI size)" : "3240 um x 540 um";
    std::string runs = fmt::format("{}, {:.0f} / {:.0f} elements at d = 9 / 4.5 um, tau 9 ns, 3 seeds, common distance "
                                   "{:.0f} um", size, coarse.elements, fine.elements, st.common_distance_m[0] * 1e6);
    // A run the kinetics could not continue is analysed up to where it stopped (run_polycrystal); say so in every row.
    for (const auto* row : {&coarse, &fine})
        for (const auto& why : row->failures) runs += fmt::format("; at d = {:.3g} um {}", row->res.diameter_m * 1e6, why);
    for (std::size_t q = 0; q < run::kPolyStatements; ++q) {
        const auto s = static_cast<run::PolyStatement>(q);
        const auto& info = run::poly_statements()[q];
        const auto& c = sw.statements[q];
        const double f = info.display;
        const std::string id = std::string(info.name);
        const std::string values = fmt::format("{} = {} at 9 um, {} at 4.5 um; change {:+.3g} (paired by seed, {} seeds) vs "
                                               "seed spread {:.3g} at 4.5 um: {}; {}",
                                               run::poly_statement_column(s), ms(c.values[0], f), ms(c.values[1], f),
                                               c.finest_change * f, c.changes[0].n, c.finest_spread * f,
                                               run::verdict_name(c.verdict), runs);
        const std::string unit = info.suffix.empty() ? "" : std::string(info.suffix.substr(1));
        if (claimed_converged(s, quick)) {
            if (c.verdict == run::Verdict::Undetermined) {
                ctx.fail_with_error(fmt::format("{}: no verdict ({}); {}", id, c.reason, values));
                continue;
            }
            ctx.check(verify::Basis::Convergence, id + "_change",
                      fmt::format("{}: change from d = 9 to 4.5 um vs the seed spread", info.what), c.finest_change * f, 0.0,
                      verify::Tolerance::absolute(c.finest_spread * f), unit, values);
        } else if (std::isfinite(c.values[0].mean) && std::isfinite(c.values[1].mean)) {
            ctx.report(id, fmt::format("{} at d = 4.5 um vs the study's d = 9 um", info.what), c.values[1].mean * f,
                       c.values[0].mean * f, unit, values);
        } else {
            ctx.fail_with_error(fmt::format("{}: no value at both diameters; {}", id, values));
        }
    }
}

} // namespace

void add_poly_convergence_cases(std::vector<verify::Case>& out) {
    out.push_back({"poly.convergence", "the study's polycrystal statements at d = 9 vs 4.5 um (tau fixed) against the seed spread",
                   [](verify::CaseContext& c) { run(c); },
                   // quick: 15 s of one core (verify --quick --jobs 1 --report); full: 3 seeds x (25k elements x 3.5k steps + 100k x 7k) at ~5 M
                   // element-steps/s of one core (docs/performance.md)
                   verify::Cost{.quick_s = 15.0, .full_s = 500.0}});
}

} // namespace shockdem::verification
