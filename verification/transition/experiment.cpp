// transition.experiment, transition.experiment_modern and transition.experiment_modern_flow: the coupled flyer plate
// of the study's deck (cases/flyer_plate.toml), of the modern iron's (cases/flyer_plate_modern.toml: Vinet eps,
// thermal pressure on; issue 18 item 3) and of the modern iron in a flowing lattice with a bonded interface
// (cases/flyer_plate_modern_flow.toml, the whole range) against the experimental Hugoniot
// points of data/iron_hugoniot_experiments.csv (LASL 1980, Brown, Fritz & Hixson 2000), issue 18 item 4: "say plainly
// what the study's material gives". REPORT rows (the model is not expected to match: its Hugoniot is the Murnaghan
// cold curves of Table 1, no thermal pressure, a soft eps EOS and the lattice's deviator), per source: the mean of
// the model's effective Us (sigma_xx / (rho0 up), the Rayleigh-line speed experimental tables list) and of sigma_xx at
// the points' particle velocities, against the mean of the points, with the mean and rms deviation per point in the
// note. The model's Hugoniot: symmetric impacts at v = 2 up, each row only if `hugoniot` would give it
// (run/shock_acceptance.hpp), linearly interpolated in up; points beyond the last given row are counted, not
// compared (above ~ up = 1.45 km/s the lattice cannot hold the plateau: docs/mechanics.md, "Lattice stability").
#include "verification/experiment_data.hpp"
#include "verification/impact_runs.hpp"
#include "verification/registry.hpp"
#include "core/error.hpp"
#include "run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <string>
#include <vector>

namespace shockdem::verification {
namespace {

struct ModelPoint {
    double up_km_s, us_km_s, sigma_GPa;
};

double interpolate(const std::vector<ModelPoint>& c, double up, double ModelPoint::*field) {
    auto hi = std::lower_bound(c.begin(), c.end(), up, [](const ModelPoint& p, double u) { return p.up_km_s < u; });
    if (hi == c.begin()) return (*hi).*field;
    if (hi == c.end()) return c.back().*field;
    const auto lo = hi - 1;
    const double w = (up - lo->up_km_s) / (hi->up_km_s - lo->up_km_s);
    return (*lo).*field + w * ((*hi).*field - (*lo).*field);
}

// How one deck's Hugoniot is sampled: speeds from 1100 m/s (up 0.55 km/s, below the lowest point) to v_max in steps
// of step_full (quick: step_quick), with the deck's plates (quick: run::quick_plate_overrides()) or `plates` in both.
struct Sampling {
    double v_max, step_full, step_quick = 400.0;
    std::vector<std::string> plates;  // empty: the deck's own plates (quick: the quick plates)
};

// One deck's Hugoniot against the data; `label` names the model in rows and figures, `tag` the figure and table ids.
void experiment_of(verify::CaseContext& ctx, const char* deck, const char* label, const char* tag, const Sampling& sm) {
    const double v_max = sm.v_max;
    std::vector<Experiment> exp;
    try {
        exp = load_experiments(experiments_file());
    } catch (const std::exception& e) {
        ctx.fail_missing_reference(verify::Basis::Experiment, "data", e.what());
        return;
    }
    std::vector<ModelPoint> model;
    std::string refused;
    const double step = ctx.quick() ? sm.step_quick : sm.step_full;
    const std::vector<std::string> plates =
        !sm.plates.empty() ? sm.plates : ctx.quick() ? run::quick_plate_overrides() : std::vector<std::string>{};
    for (double v = 1100.0; v <= v_max + 1e-9; v += step) {
        // A run that fails as a computation is that speed's refusal, as in `hugoniot` (the other speeds still count).
        const CachedImpact* found = nullptr;
        try {
            found = &cached_impact(deck, v, plates);
        } catch (const SolverError&) {
        }
        if (!found || !found->m.refused.empty() || found->m.waves.empty()) {
            refused += fmt::format("{}{:.0f}", refused.empty() ? "" : ", ", v);
            continue;
        }
        const auto& f = found->m.final_state;
        model.push_back({f.up_m_s * 1e-3, f.us_m_s * 1e-3, f.sigma_xx_Pa * 1e-9});
    }
    if (model.size() < 2) {
        ctx.fail_with_error(fmt::format("fewer than two model rows between 1100 and {:.0f} m/s (refused: {})", v_max, refused));
        return;
    }
    const double up_max = model.back().up_km_s;
    struct Stats {
        int beyond = 0;
        double us_model = 0, us_exp = 0, s_model = 0, s_exp = 0;
        DeviationStats dev;
    };
    std::map<std::string, Stats> by_source;
    DeviationStats all;  // every point within the model's rows, both sources
    int beyond_all = 0;
    verify::DataTable pts{fmt::format("experiment_deviation{}", tag),
                          "experimental points within the model's range: up, Us and P of the point, the model's effective Us "
                          "and sigma_xx at that up, deviations in %",
                          {"up_km_s", "us_exp_km_s", "p_exp_GPa", "us_model_km_s", "sigma_model_GPa", "dus_pct", "dsigma_pct"},
                          {}};
    for (const auto& e : exp) {
        Stats& s = by_source[e.source];
        if (e.up_km_s < model.front().up_km_s || e.up_km_s > up_max) {
            ++s.beyond;
            ++beyond_all;
            continue;
        }
        const double us = interpolate(model, e.up_km_s, &ModelPoint::us_km_s);
        const double sg = interpolate(model, e.up_km_s, &ModelPoint::sigma_GPa);
        const auto [dus, ds] = s.dev.add(us, sg, e);
        all.add(us, sg, e);
        s.us_model += us;
        s.us_exp += e.us_km_s;
        s.s_model += sg;
        s.s_exp += e.p_GPa;
        pts.rows.push_back({e.up_km_s, e.us_km_s, e.p_GPa, us, sg, dus, ds});
    }
    ctx.table(pts);
    int k = 0;
    for (const auto& [source, s] : by_source) {
        const std::string id = fmt::format("source{}", ++k);
        if (s.dev.n == 0) {
            ctx.report(id + "/beyond", fmt::format("points of {} beyond the model's range (up > {:.3f} km/s)", source, up_max),
                       s.beyond, 0.0, "points", "no model row there to compare with (rows refused: " + refused + " m/s)");
            continue;
        }
        const double n = s.dev.n;
        const std::string note =
            fmt::format("{}: {} points within the model's rows (up {:.2f}-{:.2f} km/s); per point mean {:+.1f} %, rms {:.1f} % in Us; mean {:+.1f} %, "
                        "rms {:.1f} % in sigma_xx; {} more points beyond the model's last row (up {:.3f} km/s; refused: {} "
                        "m/s)",
                        source, s.dev.n, model.front().up_km_s, up_max, s.dev.mean_us(), s.dev.rms_us(), s.dev.mean_p(),
                        s.dev.rms_p(), s.beyond, up_max, refused);
        ctx.report(id + "/us", fmt::format("mean effective Us: {} vs {} ({} points)", label, source, s.dev.n),
                   s.us_model / n, s.us_exp / n, "km/s", note);
        ctx.report(id + "/sigma", fmt::format("mean sigma_xx: {} vs {} ({} points)", label, source, s.dev.n),
                   s.s_model / n, s.s_exp / n, "GPa", note);
    }
    // Issue 18's goal for the modern iron: <= 3 % rms in effective Us over all points at up 0.57-2.97 km/s. A REPORT
    // row (the rms against the goal, and how many points the model's rows cover), not a pass/fail.
    if (all.n > 0)
        ctx.report("all/us_rms", fmt::format("rms deviation of the effective Us over every point within the model's rows, {}", label),
               all.rms_us(), 3.0, "%",
               fmt::format("{} of {} points within the model's rows (up {:.2f}-{:.2f} km/s), mean {:+.1f} %; sigma_xx rms "
                           "{:.1f} %; the reference is issue 18's goal (<= 3 % over all points at up 0.57-2.97 km/s)",
                           all.n, all.n + beyond_all, model.front().up_km_s, up_max, all.mean_us(), all.rms_p()));
    verify::Series mod{fmt::format("{} (cases/{})", label, deck), {}, {}, "line"};
    for (const auto& m : model) {
        mod.x.push_back(m.up_km_s);
        mod.y.push_back(m.us_km_s);
    }
    verify::Series ex{"experiments (LASL 1980, Brown et al. 2000)", {}, {}, "markers"};
    for (const auto& e : exp) {
        ex.x.push_back(e.up_km_s);
        ex.y.push_back(e.us_km_s);
    }
    ctx.figure({fmt::format("transition_us_up_experiment{}", tag), fmt::format("Us-up: {} against experiment", label), "u_p (km/s)",
                "effective U_s (km/s)", {mod, ex},
                fmt::format("Effective (Rayleigh-line) Us of the model's final state; rows refused at {} m/s.", refused)});
}

// The study's deck to 3000 m/s (every speed above is refused: shock.high_speed); the modern iron's to 3700 m/s (up
// 1.85 km/s: docs/results/flyer_modern has every speed to 6000 m/s, refused from 3200 m/s on, most runs above 3800
// m/s failing in the broken lattice), each refusal counted, the points beyond counted.
void experiment(verify::CaseContext& ctx) { experiment_of(ctx, "flyer_plate.toml", "the study's model", "", {3000.0, 100.0, 400.0, {}}); }
void experiment_modern(verify::CaseContext& ctx) {
    experiment_of(ctx, "flyer_plate_modern.toml", "the modern iron", "_modern", {3700.0, 200.0, 400.0, {}});
}
// The modern iron in a lattice that flows above Y = 1 GPa with a bonded interface (cases/flyer_plate_modern_flow.toml)
// over its range, 1100-5800 m/s in steps of 470 (quick: 1175) m/s (up 0.55-2.9 km/s: 5900 and 6000 m/s break up,
// docs/results/flyer_modern_flow/README.md). Plates of 2400 um for 0.27 us in both sizes: the shock (Us <= 8.44 km/s)
// stays inside the target and the flyer's rear release has not started (2400 um / 8.44 km/s = 0.28 us), and the rows
// agree with the full 6400 um plates' (sigma_xx to 1e-4, the fitted Us to 0.2 %: the README).
void experiment_modern_flow(verify::CaseContext& ctx) {
    experiment_of(ctx, "flyer_plate_modern_flow.toml", "the modern iron, flowing lattice", "_modern_flow",
                  {5800.0, 470.0, 1175.0,
                   {"geometry.flyer_length=2400um", "geometry.target_length=2400um", "run.end_time=0.27us",
                    "run.snapshot_interval=15ns"}});
}

} // namespace

void add_transition_experiment_cases(std::vector<verify::Case>& out) {
    out.push_back({"transition.experiment",
                   "the study's coupled flyer-plate Hugoniot against the experimental points, per source (REPORT)", experiment,
                   verify::Cost{.quick_s = 3.0, .full_s = 40.0}});
    out.push_back({"transition.experiment_modern",
                   "the modern iron's coupled flyer-plate Hugoniot (cases/flyer_plate_modern.toml) against the experimental "
                   "points, per source (REPORT)",
                   experiment_modern, verify::Cost{.quick_s = 8.0, .full_s = 150.0}});
    out.push_back({"transition.experiment_modern_flow",
                   "the modern iron in a lattice flowing above Y = 1 GPa, bonded interface "
                   "(cases/flyer_plate_modern_flow.toml), against every experimental point, per source (REPORT)",
                   experiment_modern_flow, verify::Cost{.quick_s = 40.0, .full_s = 90.0}});
}

} // namespace shockdem::verification
