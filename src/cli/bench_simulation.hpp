#pragma once
// What the benches share for a simulation that may be decomposed over MPI ranks (ranks/slab_domain.hpp): under mpirun
// on several ranks one simulation in slabs along x, else the undecomposed one; and a digest of the final state that is
// the same for any rank count exactly when the state is, bit for bit.
#include "dem/simulation.hpp"
#include "ranks/slab_domain.hpp"

#include <cstdint>
#include <memory>

namespace shockdem::cli {

struct BenchSimulation {
    std::unique_ptr<ranks::SlabDomain> domain;  // null: one rank
    std::unique_ptr<dem::Simulation> sim;
    // Collective: the slowest rank's value (one rank: the value).
    double slowest(double seconds) const { return domain ? domain->max_over_processes(seconds) : seconds; }
    double ghosts_max() const { return domain ? domain->max_over_processes(static_cast<double>(domain->ghost_count())) : 0.0; }
};

// The whole model's configuration on every rank: decomposed when this process is one of several ranks.
BenchSimulation make_bench_simulation(dem::Configuration whole, const dem::BondLawMaterial& material,
                                      const dem::SimulationParams& params);

// Collective: a sum over the owned elements of a hash of each one's id and final x, y, vx, vy, fx, fy bits (with_model:
// also lambda, temperature, pressure), independent of the elements' order and of how they are spread over ranks.
std::uint64_t state_digest(const BenchSimulation& b, bool with_model);

} // namespace shockdem::cli
