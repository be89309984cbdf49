#include "run/convergence.hpp"

#include "run/memory_estimate.hpp"

#include "core/error.hpp"
#include "dem/threads.hpp"
#include "numerics/brent_root.hpp"
#include "run/distributed_runs.hpp"
#include "run/result_archive.hpp"
#include "run/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <fmt/format.h>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

namespace shockdem::run {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A length or time as a --set value in SI: "{}" is the shortest representation that reads back to the same double.
std::string si(double v, const char* unit) { return fmt::format("{} {}", v, unit); }

double v_m(const io::Deck& deck) { return deck.material.data.material.transformation_speed_m_s; }

// The deck's own diameter, given again (e.g. 9 um in the list): the same resolution within round-off.
bool same_diameter(double a, double b) { return std::abs(a - b) <= 1e-12 * std::abs(b); }

} // namespace

std::string_view tau_rule_name(TauRule r) {
    switch (r) {
    case TauRule::Scaled: return "scaled";
    case TauRule::Fixed: return "fixed";
    case TauRule::None: break;
    }
    return "none";
}

std::string_view sweep_name(SweepKind s) { return s == SweepKind::Courant ? "courant" : "diameter"; }

TauRule deck_tau_rule(const io::Deck& deck) {
    if (!deck.material.transition) return TauRule::None;
    return deck.transition.tau_s ? TauRule::Fixed : TauRule::Scaled;
}

double deck_tau_s(const io::Deck& deck) {
    if (!deck.material.transition) return kNaN;
    return deck.transition.tau_s.value_or(deck.geometry.element_diameter_m / v_m(deck));
}

std::vector<std::string> resolution_overrides(const io::Deck& base, const Resolution& r) {
    if (!(r.courant > 0.0 && r.courant < io::kCourantVerletLimit))
        throw InputError(fmt::format("courant {} is outside (0, {:.3f})", r.courant, io::kCourantVerletLimit));
    if (!(r.diameter_m > 0.0) || !std::isfinite(r.diameter_m))
        throw InputError(fmt::format("element diameter {} m must be positive", r.diameter_m));
    const TauRule own = deck_tau_rule(base);
    if ((own == TauRule::None) != (r.tau_rule == TauRule::None))
        throw InputError(fmt::format("tau rule '{}' does not apply to a deck {} transition", tau_rule_name(r.tau_rule),
                                     own == TauRule::None ? "without" : "with"));
    const auto& g = base.geometry;
    const double d0 = g.element_diameter_m, s = r.diameter_m / d0;
    std::vector<std::string> o;
    o.push_back(fmt::format("run.courant={}", r.courant));
    if (!same_diameter(r.diameter_m, d0)) {
        o.push_back("geometry.element_diameter=" + si(r.diameter_m, "m"));
        o.push_back("geometry.thickness=" + si(g.thickness_m * s, "m"));
        if (g.setup == io::SetupKind::Polycrystal) {
            // The box and the grains stay; the wall layer's lattice needs whole rows across the periodic width.
            const double rows = g.width_m / r.diameter_m;
            if (base.grains.wall_layer_columns > 0 && std::abs(rows - std::round(rows)) > 1e-9 * rows)
                throw InputError(fmt::format("element diameter {:.6g} um: the polycrystal width {:.6g} um is {:.6g} d, not a "
                                             "whole number of rows (grains.wall_layer_columns = {} needs whole rows)",
                                             r.diameter_m * 1e6, g.width_m * 1e6, rows, base.grains.wall_layer_columns));
        } else {
            // Keep the number of rows across the period: width = rows * d (the deck's width / d rows).
            o.push_back("geometry.width=" + si(g.width_m / d0 * r.diameter_m, "m"));
        }
        o.push_back("run.profile_bin=" + si(base.run.profile_bin_m / d0 * r.diameter_m, "m"));
    }
    // Tau: the deck's own setting wherever it already is the rule asked for. Fixed tau is the deck's tau at its d.
    if (r.tau_rule == TauRule::Scaled && own == TauRule::Fixed) o.push_back("transition.tau=d_over_vm");
    if (r.tau_rule == TauRule::Fixed && own == TauRule::Scaled && !same_diameter(r.diameter_m, d0))
        o.push_back("transition.tau=" + si(deck_tau_s(base), "s"));
    return o;
}

std::vector<SweepPlan> plan_sweeps(const io::Deck& base, const std::vector<double>& courants,
                                   const std::vector<double>& diameters_m, bool tau_scaled, bool tau_fixed) {
    const double c0 = base.run.courant, d0 = base.geometry.element_diameter_m;
    const TauRule own = deck_tau_rule(base);
    std::vector<SweepPlan> plans;
    auto add = [&](SweepKind kind, TauRule rule, const std::vector<double>& hs) {
        if (hs.empty()) return;
        SweepPlan p{kind, rule, hs, {}};
        for (double h : hs) p.resolution.push_back(kind == SweepKind::Courant ? Resolution{h, d0, rule} : Resolution{c0, h, rule});
        plans.push_back(std::move(p));
    };
    add(SweepKind::Courant, own, courants);
    if (own == TauRule::None) {
        add(SweepKind::Diameter, TauRule::None, diameters_m);
    } else {
        if (tau_scaled) add(SweepKind::Diameter, TauRule::Scaled, diameters_m);
        if (tau_fixed) add(SweepKind::Diameter, TauRule::Fixed, diameters_m);
    }
    return plans;
}

double observed_order(double q1, double q2, double q3, double r) { return observed_order_of_changes(q2 - q1, q3 - q2, r); }

double observed_order_of_changes(double change1, double change2, double r) {
    const double a = std::abs(change1), b = std::abs(change2);
    if (!std::isfinite(a) || !std::isfinite(b) || !(a > 0.0) || !(b > 0.0) || !(r > 1.0) || !std::isfinite(r))
        return kNaN;
    return std::log(a / b) / std::log(r);
}

std::vector<Quantity> hugoniot_quantities(std::size_t waves) {
    std::vector<Quantity> q = {{"up_km_s", 1e-3}, {"sigma_xx_GPa", 1e-9}, {"v_over_v0", 1.0}, {"us_km_s", 1e-3}};
    for (std::size_t k = 1; k <= waves; ++k) {
        q.push_back({fmt::format("w{}_us_km_s", k), 1e-3});
        q.push_back({fmt::format("w{}_up_km_s", k), 1e-3});
        q.push_back({fmt::format("w{}_sigma_xx_GPa", k), 1e-9});
        q.push_back({fmt::format("w{}_v_over_v0", k), 1.0});
    }
    return q;
}

std::vector<double> hugoniot_values(const analysis::ShockMeasurement& m, std::size_t waves) {
    std::vector<double> v;
    if (m.waves.empty()) v.assign(4, kNaN);
    else v = {m.final_state.up_m_s, m.final_state.sigma_xx_Pa, m.final_state.v_over_v0, m.final_state.us_m_s};
    for (std::size_t k = 0; k < waves; ++k) {
        if (k < m.waves.size()) {
            const auto& w = m.waves[k];
            v.insert(v.end(), {w.us_m_s, w.up_m_s, w.sigma_xx_Pa, w.v_over_v0});
        } else {
            v.insert(v.end(), {kNaN, kNaN, kNaN, kNaN});
        }
    }
    return v;
}

void compute_sweep_orders(Sweep& s) {
    s.diffs.clear();
    s.pair_ratio.clear();
    s.orders.clear();
    s.triple_ratio.clear();
    const std::size_t n = s.values.size();
    for (std::size_t k = 0; k + 1 < n; ++k) {
        std::vector<double> d(s.values[k].size());
        for (std::size_t q = 0; q < d.size(); ++q) d[q] = s.values[k + 1][q] - s.values[k][q];
        s.diffs.push_back(std::move(d));
        s.pair_ratio.push_back(s.h[k] / s.h[k + 1]);
    }
    for (std::size_t k = 0; k + 2 < n; ++k) {
        const double r1 = s.pair_ratio[k], r2 = s.pair_ratio[k + 1];
        // The three-point order needs one refinement ratio; two different ones would need an iteration.
        const double r = std::abs(r1 - r2) <= 1e-9 * std::abs(r1) ? r1 : kNaN;
        std::vector<double> p(s.values[k].size());
        for (std::size_t q = 0; q < p.size(); ++q)
            p[q] = observed_order(s.values[k][q], s.values[k + 1][q], s.values[k + 2][q], r);
        s.orders.push_back(std::move(p));
        s.triple_ratio.push_back(r);
    }
}

namespace {
// One run's part of the study; crosses MPI ranks (run/distributed_runs.hpp).
struct Outcome {
    analysis::ShockMeasurement m;
    std::size_t particles = 0;
    double dt_s = 0.0, wall_s = 0.0;
    template <class Archive>
    void serialize(Archive& ar) { ar(m, particles, dt_s, wall_s); }
};
} // namespace

ConvergenceStudy convergence_study(const std::filesystem::path& deck_file, const ConvergenceOptions& opt) {
    std::vector<std::string> base_sets = opt.overrides;
    if (opt.impact_speed_m_s) base_sets.push_back(fmt::format("geometry.impact_speed={} m/s", *opt.impact_speed_m_s));
    const io::Deck base = io::load_deck(deck_file, base_sets);
    if (opt.courants.empty() && opt.diameters_m.empty()) throw InputError("converge: no resolutions to run");

    ConvergenceStudy st;
    st.base_courant = base.run.courant;
    st.base_diameter_m = base.geometry.element_diameter_m;
    st.base_tau_rule = deck_tau_rule(base);
    st.base_tau_s = deck_tau_s(base);
    st.rows_across = base.geometry.width_m / base.geometry.element_diameter_m;

    // The rows, sweep by sweep.
    for (const SweepPlan& p : plan_sweeps(base, opt.courants, opt.diameters_m, opt.tau_scaled, opt.tau_fixed)) {
        Sweep s;
        s.kind = p.kind;
        s.tau_rule = p.tau_rule;
        s.h = p.h;
        for (const Resolution& r : p.resolution) {
            ConvergenceRow row;
            row.sweep = p.kind;
            row.res = r;
            s.rows.push_back(st.rows.size());
            st.rows.push_back(row);
        }
        st.sweeps.push_back(std::move(s));
    }

    // Distinct decks (identical override lists give identical runs: the stepper is deterministic).
    std::vector<std::vector<std::string>> run_sets;
    std::map<std::vector<std::string>, std::size_t> index_of;
    for (auto& row : st.rows) {
        auto sets = base_sets;
        for (auto& o : resolution_overrides(base, row.res)) sets.push_back(std::move(o));
        auto [it, fresh] = index_of.emplace(sets, run_sets.size());
        if (fresh) run_sets.push_back(std::move(sets));
        row.run_index = it->second;
    }
    st.distinct_runs = run_sets.size();
    // Load every deck before any run, so a bad deck fails at once (and on this thread).
    std::vector<io::Deck> decks;
    decks.reserve(run_sets.size());
    for (const auto& sets : run_sets) decks.push_back(io::load_deck(deck_file, sets));
    std::vector<Resolution> run_res(run_sets.size());  // each run as its first row names it (progress lines)
    for (auto it = st.rows.rbegin(); it != st.rows.rend(); ++it) run_res[it->run_index] = it->res;

    std::vector<Outcome> out(run_sets.size());
    numerics::disable_gsl_abort();  // once, before any thread: GSL failures come back as return codes
    std::size_t done = 0;
    std::mutex lock;
    const unsigned jobs = dem::jobs_or_cores(opt.jobs);
    // Up to `jobs` runs are in memory at once: check the largest that many times before any starts.
    if (!decks.empty()) {
        std::size_t largest = 0;
        for (std::size_t i = 1; i < decks.size(); ++i)
            if (estimate_memory(decks[i]).bytes > estimate_memory(decks[largest]).bytes) largest = i;
        check_memory(estimate_memory(decks[largest]),
                     static_cast<double>(std::min<std::size_t>(jobs, decks.size())),
                     decks[largest].where("geometry.element_diameter"));
    }
    // The first failed run in run order is rethrown (run::for_each_run_over_ranks: under mpirun the runs spread over
    // the ranks, and rank 0 gets every outcome back).
    const bool output_rank = for_each_run_over_ranks(decks.size(), jobs, out, [&](std::size_t i) {
        Outcome& o = out[i];
        const auto t0 = std::chrono::steady_clock::now();
        RunOptions ro;  // in memory: no files; no per-run progress lines (they would interleave)
        ro.quiet = true;
        const RunResult r = run_deck(decks[i], ro);
        o.m = measure_run_shock(decks[i], r);
        o.particles = r.particles;
        o.dt_s = r.dt_s;
        o.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::lock_guard<std::mutex> g(lock);
        ++done;
        if (opt.on_run_done) opt.on_run_done(run_res[i], done, runs_of_this_rank(decks.size()), o.wall_s);
    });
    if (!output_rank) {
        st.complete = false;  // another rank: its outcomes went to rank 0
        return st;
    }

    for (auto& row : st.rows) {
        const Outcome& o = out[row.run_index];
        row.m = o.m;
        row.particles = o.particles;
        row.dt_s = o.dt_s;
        row.wall_s = o.wall_s;
        row.tau_s = deck_tau_s(decks[row.run_index]);
        st.max_waves = std::max(st.max_waves, row.m.waves.size());
    }
    st.quantities = hugoniot_quantities(st.max_waves);
    for (auto& s : st.sweeps) {
        for (std::size_t r : s.rows) s.values.push_back(hugoniot_values(st.rows[r].m, st.max_waves));
        compute_sweep_orders(s);
    }
    return st;
}

} // namespace shockdem::run
