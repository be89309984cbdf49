// transition.convergence: the Hugoniot quantities of the coupled flyer impact (1000 m/s, two waves) under
// refinement, through run::convergence_study (`shockdem converge`): Courant 0.1 -> 0.05 at d = 9 um, and
// d = 9 -> 4.5 -> 2.25 um at Courant 0.1 with tau fixed at 9 ns, so the model is the same in every run and the
// changes are the discretisation error.
//
// Rows:
//  - every Hugoniot quantity of the final state (up, sigma_xx, V/V0, Rayleigh-line Us), the P1 amplitude and, at
//    full size, both wave speeds, at the two finest resolutions of each sweep: within 1 % (the requirement);
//  - the P1 amplitude extrapolated to d -> 0 (Richardson, with the order observed over the three diameters) and
//    at the finest diameter, against the shock threshold computed without the DEM (GSL, static_curves.hpp),
//    within 1 %. The P1 plateau converges slowly (order ~0.5-0.85: the transformation starts in the overshoot of
//    the lattice front, whose duration shrinks with d), so the deck's d = 9 um sits 2.1 % low
//    (transition.shock_threshold) while 2.25 um is within 0.6 % and the extrapolated limit within 0.2-0.3 %.
// Not checked: the P2 speed at the quick size, whose front fit over 0.45 us resolves it only to ~1 %.
#include "run/convergence.hpp"
#include "run/runner.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"
#include "verification/transition/static_curves.hpp"
#include "verification/transition/transition_runs.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

void p1_limit(verify::CaseContext& ctx, const run::ConvergenceStudy& st, const run::Sweep& sw) {
    const auto it = std::find_if(st.quantities.begin(), st.quantities.end(),
                                 [](const run::Quantity& q) { return q.name == "w1_sigma_xx_GPa"; });
    if (it == st.quantities.end() || sw.values.size() != 3) {
        ctx.fail_with_error("diameter sweep: no P1 amplitude at three diameters");
        return;
    }
    const std::size_t q = static_cast<std::size_t>(it - st.quantities.begin());
    const double a = sw.values[0][q], b = sw.values[1][q], c = sw.values[2][q];
    const auto& mat = study_iron().material;
    const double prediction = transition::shock_threshold(mat, transition::FlyerCurves(mat)).sigma_Pa;
    // Richardson with the observed order p (ratio 2 between diameters): limit = c + (c - b) / (2^p - 1). Defined only
    // for a monotone sequence converging (|c - b| < |b - a|); otherwise the row fails with that reason.
    const double r = (b - a) / (c - b);
    const std::string runs = fmt::format("P1 = {:.4f}, {:.4f}, {:.4f} GPa at d = 9, 4.5, 2.25 um (tau 9 ns)", a * 1e-9,
                                         b * 1e-9, c * 1e-9);
    if (!(r > 1.0)) {
        ctx.fail_with_error(fmt::format("P1 amplitude not converging monotonically: {}", runs));
        return;
    }
    const double p = std::log2(r);
    const double limit = c + (c - b) / (std::pow(2.0, p) - 1.0);
    ctx.check(verify::Basis::Convergence, "p1_extrapolated_vs_prediction",
              "P1 amplitude extrapolated to d -> 0 vs the shock threshold without the DEM", limit * 1e-9, prediction * 1e-9,
              verify::Tolerance::relative_to_reference(0.01), "GPa",
              fmt::format("Richardson with the observed order p = {:.2f}; {}", p, runs));
    ctx.check(verify::Basis::Convergence, "p1_finest_vs_prediction",
              "P1 amplitude at d = 2.25 um vs the shock threshold without the DEM", c * 1e-9, prediction * 1e-9,
              verify::Tolerance::relative_to_reference(0.01), "GPa", runs);
}

void convergence(verify::CaseContext& ctx) {
    run::ConvergenceOptions opt;
    if (ctx.quick()) opt.overrides = run::quick_plate_overrides();
    opt.impact_speed_m_s = 1000.0;
    opt.courants = {0.1, 0.05};
    opt.diameters_m = {9e-6, 4.5e-6, 2.25e-6};
    opt.tau_scaled = false;
    opt.tau_fixed = true;
    opt.on_run_done = [&ctx](const run::Resolution& r, std::size_t done, std::size_t total, double wall_s) {
        ctx.progress(done, total,
                     fmt::format("d = {:g} um, Courant {:g} done in {:.0f} s", r.diameter_m * 1e6, r.courant, wall_s));
    };
    const run::ConvergenceStudy st = run::convergence_study(transition::flyer_plate_deck(), opt);
    std::vector<std::string> checked = {"up_km_s", "sigma_xx_GPa", "v_over_v0", "us_km_s", "w1_sigma_xx_GPa"};
    if (!ctx.quick()) checked.insert(checked.end(), {"w1_us_km_s", "w2_us_km_s"});
    for (const auto& sw : st.sweeps) {
        const std::string sweep = std::string(run::sweep_name(sw.kind));
        const bool courant = sw.kind == run::SweepKind::Courant;
        const std::size_t expected = courant ? 2 : 3;
        if (sw.values.size() != expected) {
            ctx.fail_with_error(fmt::format("{} sweep: expected {} runs, got {}", sweep, expected, sw.values.size()));
            continue;
        }
        const std::size_t fine = expected - 1;
        for (std::size_t q = 0; q < st.quantities.size(); ++q) {
            const auto& name = st.quantities[q].name;
            if (std::find(checked.begin(), checked.end(), name) == checked.end()) continue;
            const double k = st.quantities[q].display;
            ctx.check(verify::Basis::Convergence, fmt::format("{}/{}", sweep, name),
                      fmt::format("{} at the finer {} vs the coarser (two finest, tau fixed)", name,
                                  courant ? "Courant number 0.05" : "diameter 2.25 um"),
                      sw.values[fine - 1][q] * k, sw.values[fine][q] * k, verify::Tolerance::relative_to_reference(0.01), "",
                      fmt::format("{} = {} -> {}; the finer run is the reference", sweep,
                                  courant ? "0.1 -> 0.05" : "4.5 um -> 2.25 um",
                                  ctx.quick() ? "quick plates" : "the study's plates"));
        }
        if (!courant) p1_limit(ctx, st, sw);
    }
}

} // namespace

void add_transition_convergence_cases(std::vector<verify::Case>& out) {
    out.push_back({"transition.convergence", "Hugoniot quantities under refinement (tau fixed); P1 extrapolated to d -> 0",
                   convergence, verify::Cost{.quick_s = 11.0, .full_s = 60.0}});
}

} // namespace shockdem::verification
