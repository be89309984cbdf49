#include "run/poly_convergence.hpp"

#include "core/error.hpp"
#include "dem/geometry/polycrystal.hpp"
#include "dem/threads.hpp"
#include "numerics/brent_root.hpp"
#include "run/distributed_runs.hpp"
#include "run/memory_estimate.hpp"
#include "run/result_archive.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

namespace shockdem::run {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t idx(PolyStatement s) { return static_cast<std::size_t>(s); }

bool same_ratio(double a, double b) { return std::abs(a - b) <= 1e-9 * std::abs(a); }

} // namespace

const std::array<PolyStatementInfo, kPolyStatements>& poly_statements() {
    static const std::array<PolyStatementInfo, kPolyStatements> s = {{
        {"irregularity_growth", "", 1.0, "irregularity growth d(sigma)/d(x_m)"},
        {"irregularity_at_common", "_um", 1e6, "irregularity at the common distance (um)"},
        {"gb_front_preference", "", 1.0, "GB preference at the front (boundary / interior transformed fraction)"},
        {"gb_share_early", "", 1.0, "GB share of the first transformed elements"},
        {"gb_early_enrichment", "", 1.0, "GB share of the first transformed / of the shocked elements"},
        {"critical_pressure", "_GPa", 1e-9, "critical pressure of the 27 um windows (GPa)"},
    }};
    return s;
}

std::string poly_statement_column(PolyStatement s) {
    const auto& i = poly_statements()[idx(s)];
    return std::string(i.name) + std::string(i.suffix);
}

std::string poly_statement_spread_column(PolyStatement s) {
    const auto& i = poly_statements()[idx(s)];
    return std::string(i.name) + "_spread" + std::string(i.suffix);
}

std::array<double, kPolyStatements> poly_statement_values(const PolyCase& c, double common_distance_m) {
    std::array<double, kPolyStatements> v{};
    v[idx(PolyStatement::IrregularityGrowth)] = c.irregularity_slope;
    v[idx(PolyStatement::IrregularityAtCommon)] = analysis::value_at_first_reach(c.irregularity, common_distance_m);
    v[idx(PolyStatement::GbFrontPreference)] = c.gb_front_preference;
    v[idx(PolyStatement::GbShareEarly)] = c.gb_share_transformed_early;
    v[idx(PolyStatement::GbEarlyEnrichment)] = c.gb_share_transformed_early / c.gb_share_shocked_early;
    v[idx(PolyStatement::CriticalPressure)] = c.critical_pressure_Pa;
    for (double& x : v)
        if (!std::isfinite(x)) x = kNaN;  // e.g. a share ratio 0 / 0: missing, not a number to average
    return v;
}

std::string_view verdict_name(Verdict v) {
    switch (v) {
    case Verdict::Converged: return "converged";
    case Verdict::NotConverged: return "not converged";
    case Verdict::Undetermined: break;
    }
    return "undetermined";
}

StatementConvergence converge_statement(const std::vector<double>& h, const std::vector<std::vector<double>>& per_seed) {
    StatementConvergence c;
    const std::size_t n = std::min(h.size(), per_seed.size());
    for (std::size_t k = 0; k < n; ++k) c.values.push_back(analysis::mean_spread(per_seed[k]));
    for (std::size_t k = 0; k + 1 < n; ++k) {
        // Paired by seed: the same grains at both resolutions, so the change is the discretisation's, not the grains'.
        std::vector<double> d;
        for (std::size_t s = 0; s < std::min(per_seed[k].size(), per_seed[k + 1].size()); ++s)
            if (std::isfinite(per_seed[k][s]) && std::isfinite(per_seed[k + 1][s])) d.push_back(per_seed[k + 1][s] - per_seed[k][s]);
        c.changes.push_back(analysis::mean_spread(d));
        c.pair_ratio.push_back(h[k] / h[k + 1]);
    }
    for (std::size_t k = 0; k + 2 < n; ++k) {
        const double a = c.changes[k].mean, b = c.changes[k + 1].mean;
        const double r = same_ratio(c.pair_ratio[k], c.pair_ratio[k + 1]) ? c.pair_ratio[k] : kNaN;
        // An order only where the changes shrink with one sign: otherwise the sequence is not (yet) converging.
        const bool shrinking = a * b > 0.0 && std::abs(b) < std::abs(a);
        c.orders.push_back(shrinking ? observed_order_of_changes(a, b, r) : kNaN);
    }
    c.order = c.orders.empty() ? kNaN : c.orders.back();
    c.needed_h = kNaN;
    if (n < 2) {
        c.finest_change = c.finest_spread = kNaN;
        c.reason = "one resolution: no change to judge";
        return c;
    }
    const analysis::MeanSpread& fin = c.values.back();
    const analysis::MeanSpread& ch = c.changes.back();
    c.finest_change = ch.mean;
    c.finest_spread = fin.spread;
    if (ch.n == 0 || !std::isfinite(ch.mean) || !std::isfinite(fin.mean)) {
        c.reason = "no value at both of the two finest resolutions";
        return c;
    }
    if (fin.n < 2) {
        c.reason = "one seed: no spread to compare the change with";
        return c;
    }
    if (std::abs(ch.mean) <= fin.spread) {
        c.verdict = Verdict::Converged;
        c.reason = "the last change is within the seed spread";
        return c;
    }
    c.verdict = Verdict::NotConverged;
    c.reason = "the last change exceeds the seed spread";
    if (std::isfinite(c.order) && c.order > 0.0 && fin.spread > 0.0) {
        c.needed_h = h[n - 1] * std::pow(fin.spread / std::abs(ch.mean), 1.0 / c.order);
        c.reason += "; the changes shrink with the observed order";
    } else if (n < 3) {
        c.reason += "; two resolutions: no order to extrapolate with";
    } else if (!std::isfinite(c.order)) {
        const double a = c.changes[n - 3].mean, b = c.changes[n - 2].mean;
        c.reason += a * b < 0.0 ? "; the changes change sign: no order to extrapolate with"
                  : a * b > 0.0 ? "; the changes grow: no order to extrapolate with"
                                : "; a change is zero or missing: no order to extrapolate with";
    }
    return c;
}

PolyStudyOptions poly_options_at(double d_m, double d_deck_m) {
    PolyStudyOptions o;
    const double s = d_m / d_deck_m;
    o.analysis.front_y_bin_m *= s;
    o.analysis.front_x_bin_m *= s;
    o.early_transformed_min =
        static_cast<std::size_t>(std::max(1.0, std::round(static_cast<double>(o.early_transformed_min) / (s * s))));
    return o;
}

void compute_poly_sweeps(PolyConvergenceStudy& st) {
    for (PolySweep& sw : st.sweeps)
        for (std::size_t q = 0; q < kPolyStatements; ++q) {
            std::vector<std::vector<double>> per_seed;
            for (std::size_t r : sw.rows) {
                std::vector<double> v;
                for (const auto& seed : st.rows[r].per_seed) v.push_back(seed[q]);
                per_seed.push_back(std::move(v));
            }
            sw.statements[q] = converge_statement(sw.h, per_seed);
        }
}

PolyConvergenceStudy poly_convergence_study(const std::filesystem::path& deck_file, const PolyConvergenceOptions& opt) {
    std::vector<std::string> base_sets = opt.overrides;
    if (opt.impact_speed_m_s) base_sets.push_back(fmt::format("geometry.impact_speed={} m/s", *opt.impact_speed_m_s));
    const io::Deck base = io::load_deck(deck_file, base_sets);
    if (base.geometry.setup != io::SetupKind::Polycrystal)
        throw InputError(fmt::format("{}: the polycrystal resolution study needs geometry.setup = \"polycrystal\"", deck_file.string()));
    if (opt.courants.empty() && opt.diameters_m.empty()) throw InputError("converge: no resolutions to run");
    if (opt.seeds == 0) throw InputError("--seeds: must be at least 1");
    const auto& g = base.geometry;
    for (double d : opt.diameters_m) {
        const double rows = g.width_m / d;
        if (base.grains.wall_layer_columns > 0 && std::abs(rows - std::round(rows)) > 1e-9 * rows)
            throw InputError(fmt::format("--diameters: {:.6g} um does not divide the width {:.6g} um ({:.6g} rows): the "
                                         "wall layer (grains.wall_layer_columns = {}) needs whole rows of elements",
                                         d * 1e6, g.width_m * 1e6, rows, base.grains.wall_layer_columns));
    }

    PolyConvergenceStudy st;
    st.base_courant = base.run.courant;
    st.base_diameter_m = g.element_diameter_m;
    st.base_tau_rule = deck_tau_rule(base);
    st.base_tau_s = deck_tau_s(base);
    st.speed_m_s = g.impact_speed_m_s;
    st.length_m = g.body_length_m;
    st.width_m = g.width_m;
    st.grains = base.grains.count;
    st.mean_grain_size_m = dem::mean_grain_size(st.length_m, st.width_m, st.grains);
    st.orders = opt.orders;
    if (st.orders.empty())
        st.orders.push_back(base.transition.order.value_or(base.material.data.material.kinetics_order) == thermo::KineticsOrder::Second ? 2 : 1);

    // The rows, sweep by sweep (run::plan_sweeps) and order by order.
    for (const SweepPlan& p : plan_sweeps(base, opt.courants, opt.diameters_m, opt.tau_scaled, opt.tau_fixed))
        for (int order : st.orders) {
            PolySweep s;
            s.kind = p.kind;
            s.tau_rule = p.tau_rule;
            s.order = order;
            s.h = p.h;
            for (const Resolution& r : p.resolution) {
                PolyConvergenceRow row;
                row.sweep = p.kind;
                row.order = order;
                row.res = r;
                s.rows.push_back(st.rows.size());
                st.rows.push_back(row);
            }
            st.sweeps.push_back(std::move(s));
        }

    // Distinct resolutions (identical override lists give identical runs), each a multi-seed, multi-order study.
    std::map<std::vector<std::string>, std::size_t> index_of;
    std::vector<PolyStudyOptions> options;
    std::vector<PolyStudyPlan> plans;
    for (auto& row : st.rows) {
        auto sets = base_sets;
        for (auto& o : resolution_overrides(base, row.res)) sets.push_back(std::move(o));
        const auto [it, fresh] = index_of.emplace(sets, plans.size());
        if (fresh) {
            PolyStudyOptions po = poly_options_at(row.res.diameter_m, st.base_diameter_m);
            po.analysis.stop_at_free_end = opt.stop_at_free_end;
            po.sets = sets;
            po.seeds = opt.seeds;
            po.orders = st.orders;
            plans.push_back(plan_poly_study(deck_file.string(), po));
            options.push_back(std::move(po));
        }
        row.study = it->second;
    }
    st.distinct_resolutions = plans.size();
    struct Task { std::size_t plan, c; };
    std::vector<Task> tasks;
    for (std::size_t p = 0; p < plans.size(); ++p)
        for (std::size_t c = 0; c < plans[p].decks.size(); ++c) tasks.push_back({p, c});
    st.runs = tasks.size();
    std::vector<Resolution> plan_res(plans.size());  // each study as its first row names it (progress lines)
    for (auto it = st.rows.rbegin(); it != st.rows.rend(); ++it) plan_res[it->study] = it->res;

    const unsigned jobs = dem::jobs_or_cores(opt.jobs);
    // Up to `jobs` runs are in memory at once: check the largest that many times before any starts.
    {
        const io::Deck* largest = nullptr;
        double bytes = -1.0;
        for (const auto& p : plans)
            for (const auto& d : p.decks)
                if (const double b = estimate_memory(d).bytes; b > bytes) bytes = b, largest = &d;
        if (largest)
            check_memory(estimate_memory(*largest), static_cast<double>(std::min<std::size_t>(jobs, tasks.size())),
                         largest->where("geometry.element_diameter"));
    }
    numerics::disable_gsl_abort();  // once, before any thread: GSL failures come back as return codes
    std::mutex lock;
    std::size_t done = 0;
    // The first failed run in task order is rethrown (run::for_each_run_over_ranks); a run the kinetics could not
    // continue ends early with its snapshots analysed (run_polycrystal) and is named in the row's failures.
    // Under mpirun the runs spread over the ranks as well (run/distributed_runs.hpp); rank 0 gets every case back.
    std::vector<PolyCase> cases(tasks.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) cases[i] = std::move(plans[tasks[i].plan].study.cases[tasks[i].c]);
    const bool output_rank = for_each_run_over_ranks(tasks.size(), jobs, cases, [&](std::size_t i) {
        const Task& t = tasks[i];
        PolyCase& c = cases[i];
        run_poly_case(c, plans[t.plan].decks[t.c], options[t.plan]);
        std::lock_guard<std::mutex> g(lock);
        ++done;
        if (opt.on_run_done)
            opt.on_run_done(plan_res[t.plan], c.order, c.seed, done, runs_of_this_rank(tasks.size()), c.result.wall_s);
    });
    if (!output_rank) {
        st.complete = false;  // another rank: its cases went to rank 0
        return st;
    }
    for (std::size_t i = 0; i < tasks.size(); ++i) plans[tasks[i].plan].study.cases[tasks[i].c] = std::move(cases[i]);
    for (std::size_t p = 0; p < plans.size(); ++p) {
        summarise_poly_study(plans[p].study, options[p]);
        st.studies.push_back(std::move(plans[p].study));
    }

    // The common distance of each order: the smallest last analysed front midline over all its runs.
    for (int order : st.orders) {
        double x = std::numeric_limits<double>::infinity();
        for (const auto& s : st.studies)
            for (const auto& c : s.cases)
                if (c.order == order && std::isfinite(c.final_midline_m)) x = std::min(x, c.final_midline_m);
        st.common_distance_m.push_back(std::isfinite(x) ? x : kNaN);
    }
    for (auto& row : st.rows) {
        const PolyStudy& s = st.studies[row.study];
        const std::size_t oi = static_cast<std::size_t>(std::find(st.orders.begin(), st.orders.end(), row.order) - st.orders.begin());
        row.common_distance_m = st.common_distance_m[oi];
        row.tau_s = deck_tau_s(plans[row.study].decks.front());
        double elements = 0.0, wall = 0.0;
        for (const auto& c : s.cases) {
            if (c.order != row.order) continue;
            row.seeds.push_back(c.seed);
            row.per_seed.push_back(poly_statement_values(c, row.common_distance_m));
            elements += static_cast<double>(c.result.elements);
            wall += c.result.wall_s;
            if (!c.result.failure.empty()) row.failures.push_back(fmt::format("seed {}: {}", c.seed, c.result.failure));
        }
        const double n = static_cast<double>(std::max<std::size_t>(1, row.seeds.size()));
        row.elements = elements / n;
        row.wall_s = wall / n;
        for (std::size_t q = 0; q < kPolyStatements; ++q) {
            std::vector<double> v;
            for (const auto& seed : row.per_seed) v.push_back(seed[q]);
            row.stats[q] = analysis::mean_spread(v);
        }
    }
    compute_poly_sweeps(st);
    return st;
}

} // namespace shockdem::run
