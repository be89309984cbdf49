#pragma once
// The work the element model does on the lattice (simulation.hpp, diagnostics.hpp Totals::model_work): when it changes
// an element's radius or lambda, the pair energies change at fixed positions. Per step (x at t + dt, velocities at
// t + dt/2):
//   W = U(x, new radii / lambda) - U(x, old)  +  (dt/2) sum_i v_i . (F_i(new) - F_i(old)).
// The first term is the pair energy the change creates at fixed positions (sum dU/dr dr + dU/dlambda dlambda); the
// second is what the closing half kick of this step gives the kinetic energy because it uses the new force instead of
// the old one. Velocity Verlet conserves K + U to O(dt^2) only for a fixed potential; with this term the ledger
// K + U + D - W closes to the Verlet error (the term is O(dt) and vanishes as dt -> 0).
// Only the pairs with a changed element are visited (a few per cent of the list in a transformation front), found
// from the changed elements through each list's index, their energy and force from PairEnergyTable (the law's, no
// square root, one cache line per lambda node) through the pair kernel (pair_terms.hpp). Sums over fixed chunks of
// the changed elements, added in chunk order: the same bits for any thread count.
#include "dem/bond_law.hpp"
#include "dem/boundaries.hpp"
#include "dem/box.hpp"
#include "dem/pair_energy_table.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::dem {

class ModelWorkLedger {
public:
    // The lambda and radius the pair energies hold now (after construction, a restore or an external edit).
    void reset(const Particles& p);
    // Frees the per-element arrays (no element model: nothing to account); reset() before the next account().
    void release();
    // After the element model's update: the work it did in this step [J], and the elements it changed (changed()).
    // owned (a decomposed simulation's, domain.hpp; null: every element): a pair counts half per owned end, the wall
    // for owned elements (summed over processes, each pair's change once).
    double account(const BondLaw& law, double h, double dt, const Particles& p, const Box& box, const BondList& bonds,
                   const ContactList& contacts, const WallParams& wall, const std::uint8_t* owned = nullptr);
    // The elements whose lambda or radius the last account() saw change, in increasing index.
    const std::vector<std::uint32_t>& changed() const { return changed_list_; }
    std::size_t memory_bytes() const { return heap_bytes(lambda_seen_, radius_seen_, flags_, changed_list_, block_changed_); }

private:
    // Per element: its values changed in this step.
    static constexpr std::uint8_t kChanged = 1;
    std::vector<double> lambda_seen_, radius_seen_;
    std::vector<std::uint8_t> flags_;
    std::vector<std::uint32_t> changed_list_;
    std::vector<std::uint32_t> block_changed_;  // account(): changed elements per block of elements, then offsets
    PairEnergyTable table_;  // built on first use (a cache, not state)
};

} // namespace shockdem::dem
