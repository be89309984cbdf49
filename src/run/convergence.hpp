#pragma once
// Resolution study of a deck (`shockdem converge`, docs/convergence.md): the case is rerun at several Courant
// numbers (at the deck's element diameter) and several element diameters (at the deck's Courant number), each run
// analysed exactly as `shockdem hugoniot` does (analysis::measure_shock, t_min = 0.1 end_time), and the changes of
// every Hugoniot quantity between successive resolutions and the observed order p are computed.
//
// Changing d keeps the body's cross-section in elements: element_diameter = d, thickness and width scale with
// d / d_deck (the deck's rows across the period stay the same), run.profile_bin scales with d / d_deck. The plate
// lengths, impact speed, end time and snapshot cadence stay. With the transition on, the relaxation time follows one
// of two rules: scaled (tau = d / v_m, the study's rule: the model changes with d) or fixed (tau = the deck's tau at
// its own d, e.g. 9 ns for cases/flyer_plate.toml, whatever d: only this sweep is a numerical convergence test).
// SI throughout; no files, no CLI.
#include "analysis/hugoniot.hpp"
#include "io/deck.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shockdem::run {

enum class TauRule { None, Scaled, Fixed };  // None: the deck has no transition
enum class SweepKind { Courant, Diameter };
std::string_view tau_rule_name(TauRule r);   // "none", "scaled", "fixed"
std::string_view sweep_name(SweepKind s);    // "courant", "diameter"

struct Resolution {
    double courant = 0.1;
    double diameter_m = 0.0;
    TauRule tau_rule = TauRule::None;
};

// The deck's own tau rule: None without transition, Scaled for tau = "d_over_vm", Fixed for a given time.
TauRule deck_tau_rule(const io::Deck& deck);
// The relaxation time a deck runs with (d / v_m or its fixed tau); NaN without transition.
double deck_tau_s(const io::Deck& deck);
// The `--set` overrides that turn `base` (loaded with its own overrides) into the run at `r`; applied after the
// base's overrides. Throws InputError if r.tau_rule is not None on a deck without transition. Flyer and wall decks
// keep their rows across (width scales with d); a polycrystal keeps its box and grains in um (width, length and
// grains unchanged: the same Voronoi grains filled with smaller elements; fillers and the wall layer follow d
// through grains.filler_ratio and grains.wall_layer_columns) and throws InputError if a wall layer cannot have
// whole rows across the width at r.diameter_m.
std::vector<std::string> resolution_overrides(const io::Deck& base, const Resolution& r);

// The sweeps a resolution study runs, in output order: the Courant sweep at the deck's d (with the deck's tau rule),
// then a diameter sweep at the deck's Courant number per tau rule (scaled, then fixed; one with rule None on a deck
// without transition). An empty list of h gives no sweep of that kind.
struct SweepPlan {
    SweepKind kind = SweepKind::Courant;
    TauRule tau_rule = TauRule::None;
    std::vector<double> h;               // courant, or diameter in m, as given
    std::vector<Resolution> resolution;  // one per h
};
std::vector<SweepPlan> plan_sweeps(const io::Deck& base, const std::vector<double>& courants,
                                   const std::vector<double>& diameters_m, bool tau_scaled, bool tau_fixed);

// p = log(|q1 - q2| / |q2 - q3|) / log(r) for three successive resolutions refined by the ratio r > 1 each time;
// NaN where it is undefined (a non-finite value, a zero difference, r <= 1).
double observed_order(double q1, double q2, double q3, double r);
// The same from the two successive changes: log(|change1| / |change2|) / log(r).
double observed_order_of_changes(double change1, double change2, double r);

// The Hugoniot quantities of a measurement, in the order of the `hugoniot` columns: final state (up, sigma_xx,
// V/V0, Us) then per wave (Us, up, sigma_xx, V/V0) for `waves` waves (NaN where the run has fewer).
struct Quantity {
    std::string name;    // display name, e.g. "up_km_s", "w1_us_km_s"
    double display = 1;  // factor from SI to the display unit (1e-3 for km/s, 1e-9 for GPa)
};
std::vector<Quantity> hugoniot_quantities(std::size_t waves);
std::vector<double> hugoniot_values(const analysis::ShockMeasurement& m, std::size_t waves);  // SI

struct ConvergenceOptions {
    std::vector<std::string> overrides;        // applied to every run first (e.g. --quick sizes, --set)
    std::optional<double> impact_speed_m_s;    // replaces geometry.impact_speed
    std::vector<double> courants = {0.2, 0.1, 0.05};
    std::vector<double> diameters_m = {18e-6, 9e-6, 4.5e-6};
    bool tau_scaled = true, tau_fixed = true;  // which diameter sweeps (transition decks only)
    unsigned jobs = 0;                         // parallel runs; 0: one per core of this process (dem::available_cores)
    // Called after each distinct run finishes (serialised by a lock; any thread): the run's resolution, the number
    // of runs done and in all, the run's wall time.
    // (done and total count this MPI rank's runs: run/distributed_runs.hpp)
    std::function<void(const Resolution&, std::size_t done, std::size_t total, double wall_s)> on_run_done;
};

struct ConvergenceRow {
    SweepKind sweep = SweepKind::Courant;
    Resolution res;
    double tau_s = 0.0;  // NaN without transition
    analysis::ShockMeasurement m;
    std::size_t particles = 0;
    double dt_s = 0.0, wall_s = 0.0;
    std::size_t run_index = 0;  // distinct run this row shares (identical decks are run once)
};

struct Sweep {
    SweepKind kind = SweepKind::Courant;
    TauRule tau_rule = TauRule::None;
    std::vector<std::size_t> rows;              // into ConvergenceStudy::rows, in the given order
    std::vector<double> h;                      // courant, or diameter in m, per row
    std::vector<std::vector<double>> values;    // [row][quantity], SI
    std::vector<std::vector<double>> diffs;     // [pair k: rows k -> k+1][quantity]: q(k+1) - q(k), SI
    std::vector<double> pair_ratio;             // h(k) / h(k+1)
    std::vector<std::vector<double>> orders;    // [triple k: rows k, k+1, k+2][quantity]
    std::vector<double> triple_ratio;           // common ratio of the triple; NaN if its two ratios differ
};

struct ConvergenceStudy {
    double base_courant = 0.0, base_diameter_m = 0.0, base_tau_s = 0.0;
    TauRule base_tau_rule = TauRule::None;
    double rows_across = 0.0;            // width / d of the base deck
    std::size_t max_waves = 0;
    std::vector<Quantity> quantities;    // hugoniot_quantities(max_waves)
    std::vector<ConvergenceRow> rows;    // Courant sweep, then each diameter sweep (scaled, then fixed)
    std::vector<Sweep> sweeps;
    std::size_t distinct_runs = 0;
    // False on an MPI rank other than 0 (run/distributed_runs.hpp): its runs went to rank 0, which has the study.
    bool complete = true;
};

// Loads `deck_file` with opt.overrides (+ the impact speed) as the base deck, runs every resolution (in parallel;
// the result does not depend on opt.jobs) and analyses them. A base deck without transition gives one diameter
// sweep with tau rule None (tau_scaled / tau_fixed are then ignored).
ConvergenceStudy convergence_study(const std::filesystem::path& deck_file, const ConvergenceOptions& opt);

// Computes diffs, ratios and orders of a sweep from its h and values.
void compute_sweep_orders(Sweep& s);

} // namespace shockdem::run
