#pragma once
// `shockdem run`: builds the simulation a deck describes, steps it to end_time and writes its output:
//   <out>/particles_NNNNNN.h5 + particles.xdmf   snapshots (all per-element fields, stable ids) and their
//                                                1D profiles (/profile: all elements; /profile_analysed:
//                                                the body the shock runs into)
//   <out>/timeseries.csv                         energies and momentum every timeseries_every steps
//   <out>/checkpoint.h5                          every checkpoint_every steps and at the end
//   <out>/deck.toml                              the deck as run (with the --set overrides noted)
// A run continued with restart_from is bit-identical to an uninterrupted one.
#include "analysis/hugoniot.hpp"
#include "analysis/free_surface.hpp"
#include "analysis/profile.hpp"
#include "coupling/transition_coupling.hpp"
#include "dem/diagnostics.hpp"
#include "io/deck.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <vector>

namespace shockdem::run {

struct BuiltSimulation;  // run/build_simulation.hpp

struct RunOptions {
    std::filesystem::path out_dir;                 // empty: no files at all (in-memory run, e.g. hugoniot)
    std::optional<std::filesystem::path> restart_from;
    bool quiet = false;
    std::ostream* progress = nullptr;              // default std::cerr
    // Called at every snapshot, after the profiles are taken (e.g. the polycrystal analysis of run/poly_run.hpp).
    std::function<void(const BuiltSimulation&)> on_snapshot;
    // Asked after each snapshot (and its on_snapshot): true ends the run there, as at end_time (an analysis that has
    // all it will use, e.g. the polycrystal statistics once the free end is disturbed: run/poly_run.hpp).
    std::function<bool()> stop_after_snapshot;
    // SIGTERM/SIGINT: finish the current stretch of steps, write a checkpoint and the last snapshot, throw
    // shockdem::Interrupted (run/interrupt.hpp). Only for the process's one run (`shockdem run`).
    bool handle_signals = false;
    // The same stop for a run inside a command that owns the handlers (a SignalGuard of its own, e.g. `poly`): a
    // recorded signal stops this run after its current stretch with shockdem::Interrupted (in memory: nothing written).
    bool stop_on_signal = false;
    // One simulation decomposed over the MPI ranks of this launch (`shockdem run` under mpirun; dem/domain.hpp): the
    // state and the snapshots are those of one process to the bit (the snapshots gathered to rank 0, which writes
    // every file); the time series' and the surface record's sums are taken over ranks (their last bits depend on the
    // rank count). Its checkpoint is the file one process writes (run/checkpoint.hpp), so a restart on any rank count
    // (one included) continues it. No on_snapshot.
    bool decompose = false;
};

struct RunResult {
    std::vector<analysis::Profile> analysed_profiles;  // one per snapshot, the analysed body only
    // The analysed body's rear free face every run.surface_every steps (analysis/free_surface.hpp; this invocation's
    // samples: a restart's record continues in surface_velocity.csv).
    std::vector<analysis::FreeSurfaceSample> surface;    dem::Totals initial, final;
    std::int64_t steps = 0;          // steps taken by this invocation
    std::int64_t final_step = 0;
    double dt_s = 0.0;
    double final_time_s = 0.0;
    std::size_t particles = 0;
    double rho0_kg_m3 = 0.0;
    double impact_speed_m_s = 0.0;
    double wave_speed_m_s = 0.0;     // small-strain c_L of the lattice
    double wall_s = 0.0;             // the run after set-up: stepping, analysis and output
    double particle_steps_per_s = 0.0;
    double setup_s = 0.0;            // building the model and the simulation (and reading a checkpoint)
    double stepping_s = 0.0;         // inside Simulation::advance only (no snapshots, analysis or output)
    double snapshot_s = 0.0;         // taking the snapshots: diagnostics, (a decomposed run's gather,) profiles, files
    std::int64_t rebalances = 0;     // a decomposed run's load balances (run/load_balance.hpp)
    std::size_t snapshots = 0;
    std::int64_t contact_builds = 0;  // contact-list rebuilds over the run (from the build, restarts included)
    std::int64_t broken_bonds = 0;    // bonds broken over the run
    double transformed_fraction = 0.0;  // mass-weighted mean lambda at the end (0 with the transition off)
    coupling::TransitionLedger ledger;  // the transition's bookkeeping at the end (zero with it off)
    coupling::TransitionTimings coupling_timings;
    kinetics::KineticsStats kinetics_totals;
};

RunResult run_deck(const io::Deck& deck, const RunOptions& opt);
// Creates an output directory (and its parents); one that cannot be created is bad input (InputError, exit 2).
void create_output_dir(const std::filesystem::path& dir);

// The CI-sized flyer plates of `verify --quick` and `converge --quick`: a 1.5 mm flyer into a 2.5 mm target to
// 0.45 us, a snapshot every 25 ns (the `--set` overrides of the study's 6.4 mm decks).
std::vector<std::string> quick_plate_overrides();

// The shock analysis every command applies to a run (`run` summary, `hugoniot`, verification): the analysed
// body's profiles, snapshots after 10 % of end_time (the waves form and separate after impact).
analysis::ShockMeasurement measure_run_shock(const io::Deck& deck, const RunResult& r);
// In memory (no files, no progress): run the deck and measure its shock.
struct MeasuredRun {
    RunResult result;
    analysis::ShockMeasurement shock;
};
MeasuredRun run_and_measure(const io::Deck& deck);

// Step at which snapshot k is taken (k = 0 at step 0; the last at the final step) and the number of steps.
std::int64_t total_steps(const io::Deck& deck, double dt);
std::vector<std::int64_t> snapshot_steps(const io::Deck& deck, double dt);

} // namespace shockdem::run
