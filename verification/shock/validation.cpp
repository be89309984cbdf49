// shock.validation: the model against experiment.
//  (1) PASS/FAIL, basis experiment: the model's shock threshold (the alpha jump to dG = dG_f with its
//      Rankine-Hugoniot heat, no DEM: verification/transition/static_curves.hpp) lies in Barker & Hollenbach's
//      measured transition window 12.9-13.7 GPa, which the study chose its dG_f to match (§2.3).
//  (2) REPORT, with the deviation in %: the experimental Hugoniot points of data/iron_hugoniot_experiments.csv
//      (shipped with the project, data/README.md). Every point has up >= 0.57 km/s and P >= 21 GPa, above the
//      13 GPa transition: two-wave states whose Us is the Rayleigh-line speed of a mixed/epsilon final state, which
//      an alpha-only model cannot reproduce by construction. The rows show by how much the alpha branch misses.
// A missing or unreadable data file is a FAIL row naming it: a comparison that silently disappears would look
// like a passing suite. SHOCKDEM_DATA_DIR, if set, replaces the data/ directory (tests use it to take it away).
// The simulated alpha Hugoniot against the alpha Murnaghan EOS is shock.rankine_hugoniot's.
#include "core/error.hpp"
#include "core/units.hpp"
#include "verification/experiment_data.hpp"
#include "verification/registry.hpp"
#include "verification/shock/shock_runs.hpp"
#include "verification/reference/reference_table.hpp"
#include "verification/study_material.hpp"
#include "verification/table1.hpp"
#include "verification/transition/static_curves.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

void validation(verify::CaseContext& ctx) {
    const auto& mat = study_iron().material;
    const auto& alpha = mat.parent;
    const double rho0 = alpha.data().rho0_kg_m3;
    const auto eos_curve = [&](double a) { return alpha.eos().pressure_at_ratio(a); };

    // (1) Barker & Hollenbach 1974 (and Boettger & Wallace 1997): forward transition on the Hugoniot at
    // 12.9-13.7 GPa; the model can be expected inside it because the study chose dG_f there. Tolerance = the
    // window's half-width about its centre.
    const transition::FlyerCurves curves(mat);
    const auto th = transition::shock_threshold(mat, curves);
    ctx.check(Basis::Experiment, "threshold_in_window", "model shock threshold (alpha Hugoniot + RH heat, no DEM) vs the "
              "measured transition stress window", th.sigma_Pa * 1e-9, 13.3, Tolerance::absolute(0.4), "GPa",
              fmt::format("Barker & Hollenbach 1974: forward transition at 12.9-13.7 GPa on the Hugoniot; the model's {:.3f} "
                          "GPa at T = {:.1f} K (the coupled DEM's P1, transition.shock_threshold, sits ~2 % lower from the "
                          "discretisation)",
                          th.sigma_Pa * 1e-9, th.T_K));

    // Figure: the simulated alpha Hugoniot on the alpha EOS Hugoniot (reference table) with the experiments.
    verify::DataTable table{"shock_alpha_hugoniot", "simulated alpha Hugoniot vs the study's alpha EOS (reference table)",
                            {"impact_m_s", "up_km_s", "us_km_s", "sigma_xx_GPa", "v_over_v0", "us_eos_km_s", "sigma_eos_GPa"},
                            {}};
    verify::Series dem_pts{"DEM (alpha, transition off)", {}, {}, "markers"};
    for (double v : shock::rh_speeds(ctx.quick())) {
        const shock::Impact& imp = shock::impact(v, ctx.quick());
        if (imp.m.waves.size() != 1) continue;  // shock.rankine_hugoniot reports it
        const auto& w = imp.m.waves[0];
        const double us_eos = reference::interpolate("hugoniot_alpha_us", w.up_m_s * 1e-3);
        table.rows.push_back({v, w.up_m_s * 1e-3, w.us_m_s * 1e-3, w.sigma_xx_Pa * 1e-9, w.v_over_v0, us_eos,
                              table1::alpha.rho0 * us_eos * w.up_m_s * 1e-6});
        dem_pts.x.push_back(w.up_m_s * 1e-3);
        dem_pts.y.push_back(w.us_m_s * 1e-3);
    }
    ctx.table(table);

    const auto file = experiments_file();
    std::vector<Experiment> exp;
    try {
        exp = load_experiments(file);
    } catch (const std::exception& e) {
        ctx.fail_missing_reference(Basis::Experiment, "experiments/data", e.what());
    }
    verify::Series eos{"alpha EOS Hugoniot (study Table 1)", {}, {}, "line"};
    verify::Series eos_eps{"epsilon EOS Hugoniot from its own rest state (study Table 1)", {}, {}, "line"};
    for (double up = 0.02; up <= 1.5; up += 0.02) {
        eos.x.push_back(up);
        eos.y.push_back(reference::interpolate("hugoniot_alpha_us", up));
        eos_eps.x.push_back(up);
        eos_eps.y.push_back(reference::interpolate("hugoniot_epsilon_us", up));
    }
    verify::Series exp_pts{"experiments (LASL 1980, Brown et al. 2000)", {}, {}, "markers"};
    std::string caption = "Simulated alpha Hugoniot (markers) on the alpha branch of the study's EOS (line; the epsilon "
                          "branch for orientation); experiments are two-wave states above the 13 GPa transition and are not "
                          "comparable with an alpha-only model.";
    if (!exp.empty()) {
        const auto below = std::count_if(exp.begin(), exp.end(), [](const Experiment& e) { return e.p_GPa < 13.0; });
        // Not a row: the file has no point the alpha-only model is comparable with; said in the figure caption.
        const std::string below_note =
            fmt::format("{} of the {} points in {} lie below 13 GPa (the lowest is {:.1f} GPa at up = {:.3f} km/s)", below,
                        exp.size(), file.filename().string(),
                        std::min_element(exp.begin(), exp.end(), [](auto& a, auto& b) { return a.p_GPa < b.p_GPa; })->p_GPa,
                        std::min_element(exp.begin(), exp.end(), [](auto& a, auto& b) { return a.up_km_s < b.up_km_s; })->up_km_s);
        caption += " " + below_note + ".";
        // The three lowest-up points: how far the alpha branch (extrapolated into epsilon territory) is from them.
        auto sorted = exp;
        std::sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.up_km_s < b.up_km_s; });
        for (std::size_t k = 0; k < std::min<std::size_t>(3, sorted.size()); ++k) {
            const auto& e = sorted[k];
            const double us = analysis::shock_state_on_curve(eos_curve, rho0, e.up_km_s * 1e3).us_m_s * 1e-3;
            ctx.report(fmt::format("experiments/up{:.3f}", e.up_km_s),
                       fmt::format("alpha-EOS Us at up = {:.3f} km/s vs experimental Rayleigh-line Us", e.up_km_s), us,
                       e.us_km_s, "km/s",
                       fmt::format("CANNOT PASS BY CONSTRUCTION: experiment at {:.1f} GPa is a two-wave alpha->epsilon state "
                                   "({}); the alpha branch deviates by {:+.1f} %",
                                   e.p_GPa, e.source, 100.0 * (us - e.us_km_s) / e.us_km_s));
        }
        // Full size only: a DEM impact at the lowest experimental up (equal plates: v = 2 up), transition off.
        if (!ctx.quick()) {
            const auto& e = sorted.front();
            const shock::Impact& imp = shock::impact(2.0 * e.up_km_s * 1e3, false);
            if (imp.m.waves.size() == 1) {
                const auto& w = imp.m.waves[0];
                ctx.report(fmt::format("experiments/dem_up{:.3f}", e.up_km_s),
                           fmt::format("DEM (alpha only) Us at up = {:.3f} km/s vs experimental Rayleigh-line Us", w.up_m_s * 1e-3),
                           w.us_m_s * 1e-3, e.us_km_s, "km/s",
                           fmt::format("CANNOT PASS BY CONSTRUCTION: the DEM stays alpha at sigma_xx = {:.1f} GPa (one wave) where "
                                       "the experiment is a two-wave state; DEM {:+.1f} % vs experiment",
                                       w.sigma_xx_Pa * 1e-9, 100.0 * (w.us_m_s * 1e-3 - e.us_km_s) / e.us_km_s));
                dem_pts.x.push_back(w.up_m_s * 1e-3);
                dem_pts.y.push_back(w.us_m_s * 1e-3);
            }
        }
        for (const auto& e : exp) {
            exp_pts.x.push_back(e.up_km_s);
            exp_pts.y.push_back(e.us_km_s);
        }
    }
    ctx.figure({"shock_us_up", "Us-up: alpha iron, transition off", "u_p (km/s)", "U_s (km/s)", {eos, eos_eps, dem_pts, exp_pts},
                caption});
}

} // namespace

void add_shock_validation_cases(std::vector<verify::Case>& out) {
    out.push_back({"shock.validation",
                   "simulated alpha Us-up vs the alpha branch of the study's EOS and vs experimental Hugoniot data",
                   validation, verify::Cost{.quick_s = 0.01, .full_s = 0.6}});
}

} // namespace shockdem::verification
