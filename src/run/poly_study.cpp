#include "run/poly_study.hpp"

#include "core/error.hpp"
#include "run/distributed_runs.hpp"
#include "run/interrupt.hpp"
#include "run/result_archive.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fmt/format.h>
#include <mutex>
#include <span>

namespace shockdem::run {
namespace {

void summarise_case(PolyCase& c, const PolyStudyOptions& o) {
    // Only the snapshots before the leading wave reaches the free end (poly_run.hpp): once reached the flag stays
    // set, so they are a prefix, viewed in place.
    const auto& all = c.result.snapshots;
    const auto valid = std::find_if(all.begin(), all.end(), [](const PolySnapshot& s) { return s.free_end_reached; });
    const std::span<const PolySnapshot> snaps(all.data(), static_cast<std::size_t>(valid - all.begin()));
    for (const auto& s : snaps)
        if (std::isfinite(s.front.midline_m) && s.front.bins_found > 0 && s.time_s > 0.0) {
            c.irregularity.x.push_back(s.front.midline_m);
            c.irregularity.y.push_back(s.front.irregularity_m);
        }
    c.irregularity_slope = analysis::slope(c.irregularity);
    const double nan = std::nan("");
    c.final_irregularity_m = c.irregularity.y.empty() ? nan : c.irregularity.y.back();
    c.final_midline_m = c.irregularity.x.empty() ? nan : c.irregularity.x.back();
    c.critical_pressure_Pa = analysis::pressure_lambda_curve(c.result.windows, o.pressure_bin_Pa, o.lambda_onset).critical_pressure_Pa;
    c.gb_share_transformed_early = c.gb_share_shocked_early = c.distance_transformed_early_m = c.distance_shocked_early_m = nan;
    for (const auto& s : snaps)
        if (s.gb.transformed >= o.early_transformed_min) {
            c.gb_share_transformed_early = s.gb.boundary_share_transformed;
            c.gb_share_shocked_early = s.gb.boundary_share_shocked;
            c.distance_transformed_early_m = s.gb.mean_distance_transformed_m;
            c.distance_shocked_early_m = s.gb.mean_distance_shocked_m;
            break;
        }
    analysis::FrontBandPooled band;
    for (const auto& s : snaps)
        if (s.gb.band_boundary + s.gb.band_interior > 0) {
            band.add(s.gb);
            ++c.gb_front_snapshots;
        }
    c.gb_front_preference = band.preference();
    c.gb_share_transformed_late = snaps.empty() ? nan : snaps.back().gb.boundary_share_transformed;
    c.gb_share_shocked_late = snaps.empty() ? nan : snaps.back().gb.boundary_share_shocked;
}

} // namespace

PolyStudyPlan plan_poly_study(const std::string& deck_file, const PolyStudyOptions& o) {
    if (o.seeds == 0) throw InputError("--seeds: must be at least 1");
    const io::Deck base = io::load_deck(deck_file, o.sets);
    if (base.geometry.setup != io::SetupKind::Polycrystal)
        throw InputError(fmt::format("{}: shockdem poly needs geometry.setup = \"polycrystal\"", deck_file));
    std::vector<int> orders = o.orders;
    if (orders.empty())
        orders.push_back(base.transition.order.value_or(base.material.data.material.kinetics_order) == thermo::KineticsOrder::Second ? 2 : 1);
    PolyStudyPlan plan;
    PolyStudy& st = plan.study;
    st.deck = deck_file;
    for (int order : orders)
        for (unsigned k = 0; k < o.seeds; ++k) {
            std::vector<std::string> sets = o.sets;
            if (o.quick) {
                const auto q = quick_poly_overrides();
                sets.insert(sets.end(), q.begin(), q.end());
            }
            sets.push_back(fmt::format("grains.seed={}", base.grains.seed + k));
            if (o.speed_m_s >= 0.0) sets.push_back(fmt::format("geometry.impact_speed={} m/s", o.speed_m_s));
            if (base.material.transition) sets.push_back(fmt::format("transition.kinetics_order={}", order));
            plan.decks.push_back(io::load_deck(deck_file, sets));
            PolyCase c;
            c.order = order;
            c.seed = base.grains.seed + k;
            st.cases.push_back(std::move(c));
        }
    st.speed_m_s = plan.decks.front().geometry.impact_speed_m_s;
    st.length_m = plan.decks.front().geometry.body_length_m;
    st.width_m = plan.decks.front().geometry.width_m;
    for (int order : orders) {
        PolyOrderSummary s;
        s.order = order;
        st.orders.push_back(std::move(s));
    }
    return plan;
}

void run_poly_case(PolyCase& c, const io::Deck& deck, const PolyStudyOptions& o) {
    c.result = run_polycrystal(deck, o.analysis);
    summarise_case(c, o);
}

void summarise_poly_study(PolyStudy& st, const PolyStudyOptions& o) {
    for (PolyOrderSummary& s : st.orders) {
        const int order = s.order;
        std::vector<double> slope, fin, pc, gte, gse, gtl, gsl, dte, dse, gfp;
        std::vector<analysis::Curve> curves;
        std::vector<analysis::PressureLambdaPoint> pooled;
        for (const auto& c : st.cases) {
            if (c.order != order) continue;
            slope.push_back(c.irregularity_slope);
            fin.push_back(c.final_irregularity_m);
            pc.push_back(c.critical_pressure_Pa);
            gte.push_back(c.gb_share_transformed_early);
            gse.push_back(c.gb_share_shocked_early);
            gtl.push_back(c.gb_share_transformed_late);
            gsl.push_back(c.gb_share_shocked_late);
            dte.push_back(c.distance_transformed_early_m);
            dse.push_back(c.distance_shocked_early_m);
            gfp.push_back(c.gb_front_preference);
            curves.push_back(c.irregularity);
            pooled.insert(pooled.end(), c.result.windows.begin(), c.result.windows.end());
        }
        s.slope = analysis::mean_spread(slope);
        s.final_irregularity_m = analysis::mean_spread(fin);
        s.critical_pressure_Pa = analysis::mean_spread(pc);
        s.gb_share_transformed_early = analysis::mean_spread(gte);
        s.gb_share_shocked_early = analysis::mean_spread(gse);
        s.gb_share_transformed_late = analysis::mean_spread(gtl);
        s.gb_share_shocked_late = analysis::mean_spread(gsl);
        s.distance_transformed_early_m = analysis::mean_spread(dte);
        s.distance_shocked_early_m = analysis::mean_spread(dse);
        s.gb_front_preference = analysis::mean_spread(gfp);
        s.irregularity_vs_distance = analysis::bin_curves(curves, 0.0, st.length_m, o.distance_bins);
        s.pooled_curve = analysis::pressure_lambda_curve(pooled, o.pressure_bin_Pa, o.lambda_onset);
    }
}

namespace {

// One case as it comes back from its rank (run/distributed_runs.hpp): the case, whether it ran to its end, and the
// signal that stopped its rank's runs (0: none).
struct CaseOutcome {
    PolyCase c;
    bool finished = false;
    int signal = 0;
    template <class Archive>
    void serialize(Archive& ar) { ar(c, finished, signal); }
};

} // namespace

PolyStudy run_poly_study(const std::string& deck_file, const PolyStudyOptions& o) {
    PolyStudyPlan plan = plan_poly_study(deck_file, o);
    PolyStudy& st = plan.study;
    std::mutex done_lock;
    std::size_t done = 0;
    st.planned_cases = plan.decks.size();
    std::vector<CaseOutcome> outcomes(plan.decks.size());
    for (std::size_t i = 0; i < outcomes.size(); ++i) outcomes[i].c = std::move(st.cases[i]);
    std::atomic<int> signal_seen{0};
    // Under mpirun the seeds spread over the ranks as well; rank 0 gets every case back and summarises the study.
    const bool output_rank = for_each_run_over_ranks(plan.decks.size(), o.jobs, outcomes, [&](std::size_t i) {
        // A recorded signal: the runs in flight stop after their current stretch, none starts (the finished stay).
        if (o.analysis.stop_on_signal && (signal_seen != 0 || SignalGuard::pending() != 0)) {
            signal_seen = SignalGuard::pending();
            outcomes[i].signal = signal_seen;
            return;
        }
        try {
            run_poly_case(outcomes[i].c, plan.decks[i], o);
        } catch (const Interrupted& e) {
            signal_seen = e.signal_number;
            outcomes[i].signal = e.signal_number;
            return;
        }
        std::lock_guard<std::mutex> g(done_lock);
        ++done;
        outcomes[i].finished = true;
        if (o.on_case_done) o.on_case_done(outcomes[i].c, done, runs_of_this_rank(plan.decks.size()));
    });
    if (!output_rank) {
        st.complete = false;  // another rank: its cases went to rank 0
        return std::move(plan.study);
    }
    std::vector<char> finished(outcomes.size(), 0);
    for (std::size_t i = 0; i < outcomes.size(); ++i) {
        st.cases[i] = std::move(outcomes[i].c);
        finished[i] = outcomes[i].finished;
        if (outcomes[i].signal != 0 && signal_seen == 0) signal_seen = outcomes[i].signal;
    }
    if (signal_seen != 0) {
        st.interrupted_by = signal_seen;
        std::vector<PolyCase> kept;
        for (std::size_t i = 0; i < st.cases.size(); ++i)
            if (finished[i]) kept.push_back(std::move(st.cases[i]));
        st.cases = std::move(kept);
        std::vector<PolyOrderSummary> orders;
        for (auto& s : st.orders)
            if (std::any_of(st.cases.begin(), st.cases.end(), [&](const PolyCase& c) { return c.order == s.order; }))
                orders.push_back(std::move(s));
        st.orders = std::move(orders);
    }
    summarise_poly_study(st, o);
    return std::move(plan.study);
}

} // namespace shockdem::run
