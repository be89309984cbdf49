#pragma once
// One simulation decomposed over the MPI ranks (dem/domain.hpp; docs/mpi.md "Domain decomposition"): slabs along x.
// Every rank builds the whole model's configuration (the builders are deterministic) and owns the elements of its
// slab, equal counts in order of x (ties by slot). Ownership stays with the element for the run (no migration yet:
// a slab's elements may spread, which costs ghosts, not correctness). At every contact rebuild each rank takes as
// ghosts the other ranks' elements within the halo of its owned elements' x range (their bounding interval, gathered
// from every rank); between rebuilds the ghosts' positions and velocities come from their owners every step, point to
// point. Bonds: every rank keeps the bonds of its owned elements (a bond between two ranks' elements is held by both
// and computed by both, the same bits), by global slot, mapped to the local slots at each rebuild.
//
// Without MPI (SHOCKDEM_MPI off, or one rank) it is a domain of one: every element owned, no ghosts.
#include "dem/domain.hpp"
#include "dem/geometry/lattice.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::ranks {

class SlabDomain final : public dem::Domain {
public:
    // Collective in spirit (every rank passes the same configuration; no message is sent here).
    explicit SlabDomain(const dem::Configuration& whole);

    // The elements change hands (collective in spirit: every rank passes the same whole model, e.g. a decomposed
    // simulation's gathered state): slabs of equal total weight (one per element) along x. The local set is then the
    // owned elements alone, as after construction; the next rehalo takes the ghosts (Simulation::adopt_whole_state).
    void repartition(const dem::Configuration& whole, std::span<const double> weights) { partition(whole, weights); }

    // This rank's owned elements (in global order) and the bonds between them: what its Simulation is built from
    // before Simulation::set_domain adds the ghosts.
    dem::Configuration owned_configuration(const dem::Configuration& whole) const;
    const std::vector<std::uint32_t>& global_slots() const override { return gid_; }
    bool first() const override { return rank_ == 0; }
    std::vector<double> gather_to_first(const std::vector<double>& mine) const override;
    std::size_t ghost_count() const;
    int rank() const { return rank_; }
    int ranks() const { return size_; }

    using dem::Domain::max_over_processes;  // the one-value form
    void max_over_processes(std::span<double> v) const override;
    // Collective: the owned elements' values of each per-local-slot array, on rank 0 as whole-model arrays in global
    // order (the undecomposed configuration's slots); empty on the other ranks.
    std::vector<std::vector<double>> gather_owned(std::span<const std::vector<double>* const> fields) const;
    std::size_t whole_size() const { return whole_size_; }
    // Seconds this rank spent in the domain's messages and reductions so far (mostly waiting for the others: the
    // ranks meet every step, so a rank's stepping time less this is its own work; run/load_balance.hpp).
    double communication_s() const { return comm_s_; }
    void sum_over_processes(std::span<double> v) const override;
    void update_ghost_kinematics(dem::Particles& p) override;
    using dem::Domain::update_ghosts;  // the one-array form
    void update_ghosts(std::span<std::vector<double>* const> fields) override;
    bool rehalo(dem::Particles& p, dem::BondList& bonds, double halo_m) override;
    void bonds_broken(const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j) override;
    const std::vector<std::uint8_t>& owned() const override { return owned_; }

private:
    // The ghosts take `fields` doubles per element from their owners: pack(slot, out) / unpack(slot, in).
    template <class Pack, class Unpack>
    void exchange(std::size_t fields, Pack&& pack, Unpack&& unpack);
    void allreduce(std::span<double> v, bool max) const;  // in place: max, else sum
    void partition(const dem::Configuration& whole, std::span<const double> weights);  // empty weights: equal counts

    int rank_ = 0, size_ = 1;
    std::size_t whole_size_ = 0;  // elements of the whole model
    std::vector<std::uint32_t> gid_;    // per local slot, increasing
    std::vector<std::uint8_t> owned_;   // per local slot
    // The bonds with an owned end, by global slot (i < j, sorted by (i, j)), with their reference vectors.
    std::vector<std::uint32_t> bond_i_, bond_j_;
    std::vector<double> bond_dx_, bond_dy_;
    // Per rank: the local slots of the owned elements it holds as ghosts (send) and of the ghosts it owns (receive),
    // both in increasing global slot.
    std::vector<std::vector<std::uint32_t>> send_, recv_;
    std::vector<std::vector<double>> send_buf_, recv_buf_;
    bool first_ = true;  // no ghosts taken yet
    mutable double comm_s_ = 0.0;  // communication_s()
    // The ghost layer is taken this much wider than asked (a fraction of the halo), so that most rebuilds find it
    // still covers the halo and keep the local arrays as they are.
    static constexpr double kHaloMargin = 0.5;
};

} // namespace shockdem::ranks
