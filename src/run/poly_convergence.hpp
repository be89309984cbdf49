#pragma once
// Resolution study of a polycrystal deck (`shockdem converge` on setup = "polycrystal"; docs/convergence.md,
// "Polycrystals"): the same Voronoi grains filled with elements of several diameters d (at the deck's Courant
// number) and/or stepped at several Courant numbers (at the deck's d), each over `seeds` grain seeds and the kinetics
// orders, reduced to the study's statements with their seed spread (run/poly_study.hpp); then, per statement, the
// change between successive resolutions paired by seed (the same grains at both), the observed order where the
// changes shrink, and a verdict: converged within the seed spread, or not.
//
// What follows d and what stays in um (so that only the discretisation changes):
//   follows d: the element diameter, the thickness (h = d), the fillers (grains.filler_ratio x d, the ratio kept),
//     the wall layer (grains.wall_layer_columns columns of d, the count kept: a numerical device, inside the wall
//     exclusion), run.profile_bin, the front line's bins (2 d in y, d in x at the deck's d: scaled by d / d_deck),
//     the free-end probe (the last 2 d), and the count that defines the 'early' instant (20 transformed elements at
//     the deck's d, x (d_deck / d)^2: the same transformed area);
//   stays: the box (body_length, width), the grains (count from grains.mean_size, seeds, angles), impact speed, end
//     time, snapshot cadence, the 27 um p-lambda windows, the +-27 um front band, the wall exclusion (the layer plus
//     one mean grain size).
// tau: scaled (d / v_m: the model changes with d) or fixed (the deck's tau at its own d: only this sweep is a
// numerical convergence test), as for flyer decks (run/convergence.hpp). SI throughout; no files, no CLI.
#include "analysis/poly/seed_spread.hpp"
#include "run/convergence.hpp"
#include "run/poly_study.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shockdem::run {

// The study's statements a polycrystal resolution study follows, in output order.
enum class PolyStatement : std::size_t {
    IrregularityGrowth,    // least-squares d(irregularity)/d(front midline) (Fig. 8: grows with distance)
    IrregularityAtCommon,  // irregularity where the midline first reaches the common distance [m]
    GbFrontPreference,     // transformed fraction of boundary / interior elements in the band at the front (Fig. 9)
    GbShareEarly,          // boundary share of the first transformed elements
    GbEarlyEnrichment,     // that share / the boundary share of the shocked elements at the same instant
    CriticalPressure,      // 27 um windows: lowest mean pressure with lambda > 0.01 [Pa] (Fig. 10)
};
inline constexpr std::size_t kPolyStatements = 6;

struct PolyStatementInfo {
    std::string_view name;    // CSV column stem, e.g. "critical_pressure"
    std::string_view suffix;  // unit suffix of the columns, e.g. "_GPa" ("" for a ratio)
    double display = 1.0;     // factor from SI to the display unit
    std::string_view what;    // one line for tables and figures
};
const std::array<PolyStatementInfo, kPolyStatements>& poly_statements();
std::string poly_statement_column(PolyStatement s);         // "critical_pressure_GPa"
std::string poly_statement_spread_column(PolyStatement s);  // "critical_pressure_spread_GPa"

// One case's statements in SI (NaN where the case has none), the irregularity taken at common_distance_m.
std::array<double, kPolyStatements> poly_statement_values(const PolyCase& c, double common_distance_m);

// --- the convergence of one statement over a sequence of resolutions (h: the diameter in m or the Courant number,
// coarse to fine), from its per-seed values per_seed[k][seed] (NaN: missing; seeds in the same order at every k).
enum class Verdict { Converged, NotConverged, Undetermined };
std::string_view verdict_name(Verdict v);  // "converged", "not converged", "undetermined"

struct StatementConvergence {
    std::vector<analysis::MeanSpread> values;   // per resolution: mean and seed spread
    std::vector<analysis::MeanSpread> changes;  // pair k -> k+1: the per-seed change q(k+1) - q(k), mean and spread
    std::vector<double> pair_ratio;             // h(k) / h(k+1)
    // Triple k (resolutions k, k+1, k+2): log(|change k| / |change k+1|) / log r, only where the two changes keep
    // their sign and shrink with one refinement ratio r; NaN otherwise.
    std::vector<double> orders;
    Verdict verdict = Verdict::Undetermined;
    double finest_change = 0.0;  // the last change (mean)
    double finest_spread = 0.0;  // the seed spread at the finest resolution
    double order = 0.0;          // the last triple's order (NaN: none)
    // Not converged with an order p > 0: the h at which a refinement pair would change the statement by no more than
    // the spread, h_f (spread / |change|)^(1/p) (changes scale as h^p); NaN: no estimate.
    double needed_h = 0.0;
    std::string reason;  // plain words, in display-free terms ("change within the seed spread", ...)
};
// Converged: the last change is no larger than the seed spread at the finest resolution (refining moves the
// statement less than the choice of grains does). Undetermined: fewer than two resolutions, a missing value at
// one of the last two, or one seed only (no spread).
StatementConvergence converge_statement(const std::vector<double>& h, const std::vector<std::vector<double>>& per_seed);

// --- the study
struct PolyConvergenceOptions {
    std::vector<std::string> overrides;      // applied to every run first (--quick sizes, --set)
    std::optional<double> impact_speed_m_s;  // replaces geometry.impact_speed
    std::vector<double> courants;            // Courant sweep at the deck's d (empty: none)
    std::vector<double> diameters_m = {9e-6, 4.5e-6, 2.25e-6};  // diameter sweep at the deck's Courant number
    bool tau_scaled = true, tau_fixed = true;  // which diameter sweeps (transition decks only)
    unsigned seeds = 3;                       // the deck's seed, +1, ...
    std::vector<int> orders;                  // kinetics orders; empty: the deck's
    unsigned jobs = 0;                        // parallel runs; 0: one per core of this process (dem::available_cores)
    bool stop_at_free_end = false;            // PolyOptions::stop_at_free_end for every run
    // After each run (one seed and order at one resolution; serialised by a lock): the resolution, order, seed,
    // runs done and in all (this MPI rank's: run/distributed_runs.hpp), the run's wall time.
    std::function<void(const Resolution&, int order, std::uint64_t seed, std::size_t done, std::size_t total, double wall_s)>
        on_run_done;
};

struct PolyConvergenceRow {
    SweepKind sweep = SweepKind::Diameter;
    Resolution res;
    double tau_s = 0.0;  // NaN without transition
    int order = 1;
    std::size_t study = 0;  // into PolyConvergenceStudy::studies (identical resolutions share one)
    std::vector<std::uint64_t> seeds;
    std::vector<std::array<double, kPolyStatements>> per_seed;  // SI
    std::array<analysis::MeanSpread, kPolyStatements> stats;    // over the seeds
    double elements = 0.0;     // mean over the seeds (the fillers differ slightly from seed to seed)
    double wall_s = 0.0;       // mean wall time per run
    double common_distance_m = 0.0;
    std::vector<std::string> failures;  // "seed N: <why the run stopped early>"
};

struct PolySweep {
    SweepKind kind = SweepKind::Diameter;
    TauRule tau_rule = TauRule::None;
    int order = 1;
    std::vector<std::size_t> rows;  // into PolyConvergenceStudy::rows, coarse to fine as given
    std::vector<double> h;          // courant, or diameter in m
    std::array<StatementConvergence, kPolyStatements> statements;
};

struct PolyConvergenceStudy {
    double base_courant = 0.0, base_diameter_m = 0.0, base_tau_s = 0.0;
    TauRule base_tau_rule = TauRule::None;
    double speed_m_s = 0.0, length_m = 0.0, width_m = 0.0, mean_grain_size_m = 0.0;
    std::size_t grains = 0;
    std::vector<int> orders;
    std::vector<double> common_distance_m;  // per order (same index as orders)
    std::vector<PolyStudy> studies;         // one per distinct resolution
    std::vector<PolyConvergenceRow> rows;   // Courant sweep, then each diameter sweep (scaled, then fixed); per order
    std::vector<PolySweep> sweeps;
    std::size_t distinct_resolutions = 0, runs = 0;
    // False on an MPI rank other than 0 (run/distributed_runs.hpp): its runs went to rank 0, which has the study.
    bool complete = true;
};

// The study's options at a resolution of diameter d for a deck of diameter d_deck: the front bins and the 'early'
// count scaled as the header says, the rest as run_poly_study's defaults.
PolyStudyOptions poly_options_at(double d_m, double d_deck_m);

// Loads `deck_file` with opt.overrides (+ the impact speed) as the base deck (setup = "polycrystal"), runs every
// (resolution, order, seed) in parallel (the result does not depend on opt.jobs) and analyses them. The common
// distance of an order is the smallest last analysed front midline over all its runs (every run reaches it).
// InputError "--diameters: ..." for a diameter at which the wall layer cannot have whole rows.
PolyConvergenceStudy poly_convergence_study(const std::filesystem::path& deck_file, const PolyConvergenceOptions& opt);

// From the rows' per-seed values: each sweep's statements (converge_statement). Called by poly_convergence_study.
void compute_poly_sweeps(PolyConvergenceStudy& st);

} // namespace shockdem::run
