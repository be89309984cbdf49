#pragma once
// The checkpoint of a run, GROMACS style: serialize() names every piece of state once and serves writing
// (io::CheckpointWriter) and reading (io::CheckpointReader) alike. It holds the whole mechanical state
// (dem::Simulation::visit_state: positions, velocities, forces, bonds, contact candidates with their
// reference positions, step, time, dt, accumulated energies) and the run's own counters. There is no RNG
// in the mechanics yet; a stochastic model would add its generator state here.
#include "coupling/transition_coupling.hpp"
#include "core/error.hpp"
#include "dem/simulation.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace shockdem::run {

// 2: heat_power, model_work, the transition coupling; 3: texts as datasets, the deck fingerprint; 4: thermal_pressure,
// thermal_work; 5: the contact list's near pairs (contacts/near_i, near_j, far_reach, promoted)
inline constexpr std::int64_t kCheckpointFormat = 5;

struct RunCounters {
    std::int64_t format = kCheckpointFormat;
    std::int64_t snapshots_written = 0;  // snapshot files 0..snapshots_written-1 exist
    std::string deck_text;               // the deck the run started from (for the record)
    // The normalised deck and material (io::Deck::fingerprint_lines, one per line) and its 64-bit FNV-1a hash:
    // a restart under another deck is refused naming the first differing key (run/restart_checks.hpp).
    std::string fingerprint_text;
    std::int64_t fingerprint_hash = 0;
};

// The run's own counters (the part of every checkpoint that is not the simulation's).
template <class Archive>
void serialize_counters(Archive& ar, RunCounters& c) {
    ar("run/format", c.format);
    if constexpr (Archive::reading)
        if (c.format != kCheckpointFormat)
            throw InputError("checkpoint format " + std::to_string(c.format) + " (this shockdem reads format " +
                             std::to_string(kCheckpointFormat) + ")");
    ar("run/snapshots_written", c.snapshots_written);
    ar("deck_text", c.deck_text);
    ar("run/fingerprint_text", c.fingerprint_text);
    ar("run/fingerprint", c.fingerprint_hash);
}

// `coupling` (may be null): the transition's state (kinetics engine, coupling bookkeeping).
template <class Archive>
void serialize(Archive& ar, dem::Simulation& sim, RunCounters& c, coupling::TransitionCoupling* coupling = nullptr) {
    serialize_counters(ar, c);
    sim.visit_state([&](const char* name, auto& value) { ar(name, value); });
    if (coupling) coupling->visit_state([&](const char* name, auto& value) { ar(name, value); });
}

// A decomposed run's checkpoint is the one a single process writes (run/decomposed_checkpoint.cpp), so one file serves
// any rank count. write: collective; rank 0 writes `file`. A restart on any rank count reads the file into the whole
// model on every rank (serialize, as one process restores it), takes its named state (named_state), builds the
// decomposed simulation from the restored elements and bonds, and gives it its part (take_decomposed_state,
// collective).
void write_decomposed_checkpoint(const std::filesystem::path& file, dem::Simulation& sim, RunCounters& c,
                                 coupling::TransitionCoupling* coupling);
dem::Simulation::NamedState named_state(dem::Simulation& whole);
dem::Simulation::NamedState named_state(coupling::TransitionCoupling& whole);
void take_decomposed_state(const dem::Simulation::NamedState& sim_state, const dem::Simulation::NamedState& model_state,
                           dem::Simulation& sim, coupling::TransitionCoupling* coupling);
// The transition's part of it: gathered to rank 0 (collective), and a rank's part given to a coupling built on
// sim.element_particles() (then its state_restored()).
dem::Simulation::NamedState gather_model_state(const dem::Simulation& sim, coupling::TransitionCoupling& c);
void take_model_state(const dem::Simulation::NamedState& model_state, const dem::Simulation& sim,
                      coupling::TransitionCoupling& c);

} // namespace shockdem::run
