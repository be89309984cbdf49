#pragma once
// The checkpoint of a run, GROMACS style: serialize() names every piece of state once and serves writing
// (io::CheckpointWriter) and reading (io::CheckpointReader) alike. It holds the whole mechanical state
// (dem::Simulation::visit_state: positions, velocities, forces, bonds, contact candidates with their
// reference positions, step, time, dt, accumulated energies) and the run's own counters. There is no RNG
// in the mechanics yet; a stochastic model would add its generator state here.
#include "coupling/transition_coupling.hpp"
#include "dem/simulation.hpp"

#include <cstdint>
#include <string>

namespace shockdem::run {

inline constexpr std::int64_t kCheckpointFormat = 2;  // 2: heat_power, model_work, the transition coupling

struct RunCounters {
    std::int64_t format = kCheckpointFormat;
    std::int64_t snapshots_written = 0;  // snapshot files 0..snapshots_written-1 exist
    std::string deck_text;               // the deck the run started from (for the record)
};

// `coupling` (may be null): the transition's state (kinetics engine, coupling bookkeeping).
template <class Archive>
void serialize(Archive& ar, dem::Simulation& sim, RunCounters& c, coupling::TransitionCoupling* coupling = nullptr) {
    ar("run/format", c.format);
    ar("run/snapshots_written", c.snapshots_written);
    ar("deck_text", c.deck_text);
    sim.visit_state([&](const char* name, auto& value) { ar(name, value); });
    if (coupling) coupling->visit_state([&](const char* name, auto& value) { ar(name, value); });
}

} // namespace shockdem::run
