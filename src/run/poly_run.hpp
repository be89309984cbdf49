#pragma once
// One polycrystal impact (setup = "polycrystal") run in memory with the analysis of issue 9 at every snapshot:
// the shock-front line, its midline and irregularity; the grain-boundary statistics of the transformed elements;
// the 27 um windows' pressure and lambda (the p-lambda cloud); and, at one snapshot, the element fields near the
// front for maps (the study's Fig. 9). The analysis itself is in src/analysis/poly/ (no particles, no files).
#include "analysis/poly/boundary_statistics.hpp"
#include "analysis/poly/front_line.hpp"
#include "analysis/poly/pressure_lambda.hpp"
#include "io/deck.hpp"
#include "run/runner.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace shockdem::run {

struct PolyOptions {
    double front_level = 0.5;        // the front: u - u_initial = front_level x impact speed (the study's 0.5)
    double front_y_bin_m = 18e-6;    // y bins of the front line (2 d)
    double front_x_bin_m = 9e-6;     // x bins inside each (d)
    double window_m = 27e-6;         // p-lambda windows along x (the study's 27 um)
    double lambda_transformed = 0.5; // "transformed" for the grain-boundary statistics
    double map_at_fraction = 0.5;    // maps at the snapshot whose front midline is nearest this fraction of the length
    double front_band_half_width_m = 27e-6;  // grain-boundary preference: |x - x_t| < this (one window), x_t the
                                             // midline of the transformation front (lambda = lambda_transformed)
    // The grain-boundary statistics leave out the wall layer and the elements that start within this many mean grain
    // sizes behind it (boundary_statistics.hpp: the wall layer's interface is a boundary the shock meets first).
    double wall_exclusion_grains = 1.0;
    double free_end_level = 0.05;    // free end disturbed: mean u - u0 of its last 2 d above this x impact speed
    bool stop_on_signal = false;     // a recorded SIGTERM/SIGINT stops the run (RunOptions::stop_on_signal)
    // End the run at the first snapshot with the free end disturbed: every statistic leaves that snapshot and the later
    // ones out (PolySnapshot::free_end_reached), so only the per-snapshot tables lose rows (converge, the verification).
    bool stop_at_free_end = false;
};

struct PolySnapshot {
    double time_s = 0.0;
    analysis::FrontLine front;
    analysis::BoundaryStatistics gb;  // wall layer and first grain left out; band around the transformation front
    double transformation_midline_m = 0.0;  // midline of the lambda = 0.5 line (NaN: none yet)
    // The leading wave has reached the free end (its elements move at more than free_end_level x v relative to the
    // initial motion): the release from there then overtakes the fronts, so this snapshot and all later ones are
    // left out of every statistic (kept in the tables, flagged).
    bool free_end_reached = false;
    double transformed_fraction = 0.0;  // mass-weighted mean lambda
};

struct PolyMaps {
    double time_s = 0.0, midline_m = 0.0;
    std::vector<double> x, y, radius, lambda, pressure_Pa;
    std::vector<std::int64_t> grain, boundary;
};

struct PolyRunResult {
    RunResult run;
    std::vector<PolySnapshot> snapshots;
    std::vector<analysis::PressureLambdaPoint> windows;  // every window of every snapshot before the free end is reached
    PolyMaps maps;
    std::size_t elements = 0, fillers = 0, grains = 0, boundary_elements = 0;
    double counted_from_x_m = 0.0;  // grain-boundary statistics: elements starting at x >= this (wall exclusion)
    double free_end_time_s = 0.0;   // first snapshot with the free end disturbed (NaN: never)
    double impact_speed_m_s = 0.0;
    // A run the kinetics or the stepper could not continue (SolverError) ends early: the snapshots taken so far
    // are kept and analysed, `failure` says why and when (empty: the run reached end_time).
    std::string failure;
    double wall_s = 0.0;  // wall time of the run (also when it ended early)
};

PolyRunResult run_polycrystal(const io::Deck& deck, const PolyOptions& opt = {});

// The CI size of `shockdem poly --quick` and the verification cases: 810 um x 135 um (the decks' grain size kept,
// so about 6 coarse or 24 fine grains, ~1600 elements) to 0.12 us, a snapshot every 10 ns.
std::vector<std::string> quick_poly_overrides();

} // namespace shockdem::run
