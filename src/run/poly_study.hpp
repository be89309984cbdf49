#pragma once
// The polycrystal study of issue 9 over several seeds (and kinetics orders): one run_polycrystal per
// (order, seed), in parallel, and the seed-to-seed statistics of what the study states: irregularity vs
// propagation distance and its growth; the grain-boundary share of the transformed elements early and late
// against their share of the shocked elements, and the boundary preference in the band at the front; the p-lambda curve and its critical pressure.
// run_poly_study = plan_poly_study + run_poly_case for every case (in parallel) + summarise_poly_study; the three
// steps are public so that a resolution study (run/poly_convergence.hpp) can run the cases of several studies in
// one pool.
#include "analysis/poly/seed_spread.hpp"
#include "io/deck.hpp"
#include "run/poly_run.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace shockdem::run {

struct PolyCase;

struct PolyStudyOptions {
    std::vector<std::string> sets;  // --set overrides (applied first)
    double speed_m_s = -1.0;        // < 0: the deck's
    unsigned seeds = 1;             // seeds deck seed, +1, ...
    std::vector<int> orders;        // kinetics orders; empty: the deck's
    unsigned jobs = 1;
    // Called after each case has run (serialised by a lock; any thread): the case, the cases done and in all (this
    // MPI rank's: run/distributed_runs.hpp).
    std::function<void(const PolyCase&, std::size_t done, std::size_t total)> on_case_done;
    bool quick = false;             // quick_poly_overrides()
    PolyOptions analysis;
    double pressure_bin_Pa = 0.5e9;  // p-lambda curve bins
    double lambda_onset = 0.01;      // critical pressure: onset of lambda > 0.01
    std::size_t distance_bins = 12;  // irregularity vs distance, over [0, length)
    // 'Early': the first snapshot with at least this many transformed (lambda > 0.5) counted elements.
    std::size_t early_transformed_min = 20;
};

struct PolyCase {
    int order = 1;
    std::uint64_t seed = 0;
    PolyRunResult result;
    analysis::Curve irregularity;        // x: front midline [m], y: irregularity [m]
    double irregularity_slope = 0.0;     // d(irregularity)/d(distance), least squares
    double final_irregularity_m = 0.0, final_midline_m = 0.0;
    double critical_pressure_Pa = 0.0;
    // Grain-boundary share of the transformed elements at the first snapshot with >= 20 transformed ("early")
    // and at the last, with the share among shocked elements at the same instants.
    double gb_share_transformed_early = 0.0, gb_share_shocked_early = 0.0;
    double gb_share_transformed_late = 0.0, gb_share_shocked_late = 0.0;
    double distance_transformed_early_m = 0.0, distance_shocked_early_m = 0.0;
    // Boundary preference at the front (boundary_statistics.hpp), pooled over the snapshots with a front band:
    // transformed fraction of the band's boundary elements / that of its interior elements (1: no preference).
    double gb_front_preference = 0.0;
    std::size_t gb_front_snapshots = 0;  // snapshots that contributed
};

struct PolyOrderSummary {
    int order = 1;
    analysis::MeanSpread slope, final_irregularity_m, critical_pressure_Pa;
    analysis::MeanSpread gb_share_transformed_early, gb_share_shocked_early, gb_share_transformed_late,
        gb_share_shocked_late, distance_transformed_early_m, distance_shocked_early_m, gb_front_preference;
    analysis::BinnedCurves irregularity_vs_distance;
    analysis::PressureLambdaCurve pooled_curve;  // all seeds' windows
};

struct PolyStudy {
    std::string deck;
    double speed_m_s = 0.0, length_m = 0.0, width_m = 0.0;
    std::vector<PolyCase> cases;  // order-major, then seed
    std::vector<PolyOrderSummary> orders;
    // Stopped by a signal (stop_on_signal): its number, and the runs planned; `cases` then holds only the finished
    // ones (and `orders` only the orders with one), summarised as a study of those.
    int interrupted_by = 0;
    std::size_t planned_cases = 0;
    // False on an MPI rank other than 0 (run/distributed_runs.hpp): its cases went to rank 0, which has the study.
    bool complete = true;
};

PolyStudy run_poly_study(const std::string& deck_file, const PolyStudyOptions& opt);

// The study's cases (order-major, then seed; results empty) and the deck each runs, all loaded before any run (a
// bad override fails at once; workers share no parser state).
struct PolyStudyPlan {
    PolyStudy study;
    std::vector<io::Deck> decks;  // decks[i] runs study.cases[i]
};
PolyStudyPlan plan_poly_study(const std::string& deck_file, const PolyStudyOptions& opt);
// Runs one case and reduces it to its statements (irregularity curve and slope, early shares, front preference,
// critical pressure). Thread-safe for distinct cases.
void run_poly_case(PolyCase& c, const io::Deck& deck, const PolyStudyOptions& opt);
// The per-order seed statistics of cases that have run.
void summarise_poly_study(PolyStudy& st, const PolyStudyOptions& opt);

} // namespace shockdem::run
