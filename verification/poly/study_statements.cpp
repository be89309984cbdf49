// poly.study: the study's polycrystal statements (Liu et al. 2014 §3.2, Figs. 6-10; spec §4.2) against what the
// model gives, as REPORT rows with their seed-to-seed spread: the front roughness grows with distance; it is
// larger in the coarse-grained model; transformation starts at grain boundaries; the critical pressures of the
// p-lambda windows (~8 GPa first order, ~10 GPa second order). Quick: the CI-sized models (810 um x 135 um, the
// decks' grain sizes) with 3 seeds; full: the study's 3240 um x 540 um with 5 seeds (long).
#include "run/parallel_runs.hpp"
#include "verification/poly/poly_models.hpp"
#include "verification/registry.hpp"

#include <cmath>
#include <fmt/format.h>
#include <mutex>

namespace shockdem::verification {
namespace {

constexpr double kSpeed = 700.0;  // the study's Fig. 6-8

std::string ms(const analysis::MeanSpread& m, double scale, const char* unit) {
    return fmt::format("{:.3g} ± {:.3g}{} over {} seeds", m.mean * scale, m.spread * scale, unit, m.n);
}

// "holds" only if the mean exceeds the reference by more than the seed spread.
const char* verdict(double mean, double spread, double ref) {
    return mean - spread > ref ? "holds beyond the seed spread" : mean + spread < ref ? "contradicted beyond the seed spread" : "within the seed spread (not resolved)";
}

void run(verify::CaseContext& ctx) {
    const bool quick = ctx.quick();
    const unsigned seeds = quick ? 3 : 5;
    // Both studies at once: their runs share the suite's workers (core/task_pool.hpp), so that no core waits idle
    // while the last run of the first study finishes.
    const std::size_t runs = 3 * seeds;  // coarse: two orders, fine: one
    std::mutex lock;
    std::size_t done = 0;
    const auto progress = [&](const char* name) {
        return [&, name](const run::PolyCase& c) {
            std::lock_guard<std::mutex> g(lock);
            ctx.progress(++done, runs,
                         fmt::format("{} order {} seed {} done in {:.0f} s", name, c.order, c.seed, c.result.wall_s));
        };
    };
    run::PolyStudy coarse, fine;
    run::for_each_in_parallel(2, 2, [&](std::size_t i) {
        if (i == 0) coarse = poly::study("poly_coarse", kSpeed, seeds, {1, 2}, quick, progress("poly_coarse"));
        else fine = poly::study("poly_fine", kSpeed, seeds, {1}, quick, progress("poly_fine"));
    });
    const auto& c1 = coarse.orders[0];
    const auto& c2 = coarse.orders[1];
    const auto& f1 = fine.orders[0];
    const std::string size = quick ? "810 um x 135 um (CI size)" : "3240 um x 540 um";
    for (const auto* pair : {&c1, &f1}) {
        const bool is_coarse = pair == &c1;
        const std::string name = is_coarse ? "coarse" : "fine";
        ctx.report(name + "_roughness_growth",
                   fmt::format("{}: d(front irregularity)/d(distance), {} m/s, {}", name, kSpeed, size), pair->slope.mean,
                   0.0, "um/um",
                   fmt::format("study Fig. 8: grows with distance (> 0). Model: {}; {}", ms(pair->slope, 1.0, ""),
                               verdict(pair->slope.mean, pair->slope.spread, 0.0)));
    }
    {
        const double r = c1.final_irregularity_m.mean / f1.final_irregularity_m.mean;
        // Spread of the ratio by first-order propagation of the two means' spreads.
        const double sr = r * std::hypot(c1.final_irregularity_m.spread / c1.final_irregularity_m.mean,
                                         f1.final_irregularity_m.spread / f1.final_irregularity_m.mean);
        ctx.report("coarse_over_fine", fmt::format("final front irregularity, coarse / fine, {}", size), r, 1.0, "",
                   fmt::format("study Fig. 8: larger for coarse grains (> 1). Coarse {}; fine {}; ratio {:.3g} ± {:.3g}: {}",
                               ms(c1.final_irregularity_m, 1e6, " um"), ms(f1.final_irregularity_m, 1e6, " um"), r, sr,
                               verdict(r, sr, 1.0)));
    }
    for (const auto* pair : {&c1, &f1}) {
        const std::string name = pair == &c1 ? "coarse" : "fine";
        const double r = pair->gb_share_transformed_early.mean / pair->gb_share_shocked_early.mean;
        const double sr = r * std::hypot(pair->gb_share_transformed_early.spread / pair->gb_share_transformed_early.mean,
                                         pair->gb_share_shocked_early.spread / pair->gb_share_shocked_early.mean);
        ctx.report(name + "_gb_first",
                   fmt::format("{}: grain-boundary share of the first transformed elements / their share of the shocked elements", name),
                   r, 1.0, "",
                   fmt::format("study Fig. 9: transformation starts at grain boundaries (> 1). Transformed {}, shocked {}; "
                               "mean distance to a boundary: transformed {}, shocked {}; {}",
                               ms(pair->gb_share_transformed_early, 1.0, ""), ms(pair->gb_share_shocked_early, 1.0, ""),
                               ms(pair->distance_transformed_early_m, 1e6, " um"), ms(pair->distance_shocked_early_m, 1e6, " um"),
                               verdict(r, sr, 1.0)));
    }
    for (const auto* pair : {&c1, &c2, &f1}) {
        const std::string name = pair == &f1 ? "fine" : "coarse";
        const int order = pair == &c2 ? 2 : 1;
        const auto& g = pair->gb_front_preference;
        ctx.report(fmt::format("{}_order{}_gb_front", name, order),
                   fmt::format("{}, order {}: transformed fraction of boundary / interior elements at the transformation front (|x - x_t| < 27 um)",
                               name, order),
                   g.mean, 1.0, "",
                   fmt::format("study Fig. 9: transformation starts at grain boundaries (> 1). {}; wall layer and first "
                               "grain left out; {}",
                               ms(g, 1.0, ""), verdict(g.mean, g.spread, 1.0)));
    }
    ctx.report("critical_pressure_first", "coarse: critical pressure of the 27 um windows (lambda > 0.01), first order",
               c1.critical_pressure_Pa.mean * 1e-9, 8.0, "GPa",
               fmt::format("study Fig. 10: ~8 GPa. Per seed {}; pooled {:.3g} GPa", ms(c1.critical_pressure_Pa, 1e-9, " GPa"),
                           c1.pooled_curve.critical_pressure_Pa * 1e-9));
    ctx.report("critical_pressure_second", "coarse: critical pressure of the 27 um windows (lambda > 0.01), second order",
               c2.critical_pressure_Pa.mean * 1e-9, 10.0, "GPa",
               fmt::format("study Fig. 10: ~10 GPa. Per seed {}; pooled {:.3g} GPa", ms(c2.critical_pressure_Pa, 1e-9, " GPa"),
                           c2.pooled_curve.critical_pressure_Pa * 1e-9));
    // The binned irregularity curves for the report.
    verify::Figure fig;
    fig.id = "poly_irregularity";
    fig.title = fmt::format("Front irregularity vs distance at {} m/s ({}), mean over seeds", kSpeed, size);
    fig.xlabel = "front midline x_m (um)";
    fig.ylabel = "irregularity (um)";
    for (const auto* pair : {&c1, &f1}) {
        verify::Series s{pair == &c1 ? "coarse" : "fine", {}, {}, "line"};
        const auto& b = pair->irregularity_vs_distance;
        for (std::size_t k = 0; k < b.x.size(); ++k)
            if (b.y[k].n > 0) {
                s.x.push_back(b.x[k] * 1e6);
                s.y.push_back(b.y[k].mean * 1e6);
            }
        fig.series.push_back(s);
    }
    ctx.figure(fig);
}

} // namespace

void add_poly_study_cases(std::vector<verify::Case>& out) {
    out.push_back({"poly.study", "the study's polycrystal statements (roughness, grain size, boundaries first, critical pressures)",
                   [](verify::CaseContext& c) { run(c); }, verify::Cost{.quick_s = 6.0, .full_s = 700.0}});
}

} // namespace shockdem::verification
