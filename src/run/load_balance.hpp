#pragma once
// Load balance of a run decomposed over MPI ranks (ranks/slab_domain.hpp, docs/mpi.md): the slabs' boundaries moved so
// that every rank carries the same estimated cost. An element weighs 1 before it transforms and w once it has begun to
// (lambda > 0: the coupled step's mixture pressure, temperature and kinetics run for it every step). w is measured: the
// ranks' own work since the last look (stepping less the time in messages) fitted as a n_0 + b n_1 over their counts of
// untransformed (n_0) and transforming or transformed (n_1) elements, w = b / a. The whole state travels through rank 0
// (gathered as for a checkpoint, broadcast, each rank taking its new part): O(N) per rebalance, meant for runs up to
// ~10^7 elements; moving only the elements that change hands is the scalable successor. The state afterwards is the
// same to the bit (a restart's machinery: run/checkpoint.hpp).
#include "io/deck.hpp"
#include "run/build_simulation.hpp"

namespace shockdem::run {

// The weight of a transforming element before one is measured (bench coupled: the coupled step is 3-4 times the
// mechanics).
inline constexpr double kTransformedWeight = 4.0;

struct BalanceLook {
    double imbalance = 1.0;             // the ranks' own work since the last look: largest over mean
    double lost_s = 0.0;                // its largest less its mean: what the imbalance cost the interval [s]
    double weight = kTransformedWeight;  // the fitted w (the previous one where the fit is not determined)
};
// Collective. my_busy_s: this rank's own work since the last look; weight: the w used so far.
BalanceLook look_at_balance(const BuiltSimulation& b, double my_busy_s, double weight);
// Collective: the whole state repartitioned with transforming elements weighing `weight` (the coupling rebuilt on the
// new owned elements).
void rebalance(BuiltSimulation& b, const io::Deck& deck, double weight);

} // namespace shockdem::run
