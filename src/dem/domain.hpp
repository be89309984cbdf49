#pragma once
// A Simulation decomposed over processes (issue 21; docs/mpi.md "Domain decomposition"). Each process owns a set of
// elements and holds ghosts of the others its owned ones interact with (bonded partners, contact candidates within
// the search range): its Particles are the owned elements and their ghosts together, stored in the global order of
// the whole model (slot order of the undecomposed configuration), so that every pass which sums an element's pairs
// in pair order (force_pass.hpp, pairs.hpp PairIndex) sums an owned element's pairs in the order one process does:
// the same bits for any number of processes. Ghost slots are overwritten with their owners' values whenever they
// are read (their own forces lack the pairs to elements beyond the ghost layer and are never used).
//
// The Simulation (simulation.hpp) calls the Domain at four points of a step: after the drift (the ghosts' x, y, vx,
// vy), in the staleness check and at a contact rebuild (exact reductions: a max over every process, min by
// negation), and before a rebuild (rehalo: the ghosts the owned elements need at the current positions). dem knows
// no transport: src/ranks implements it with MPI; ownership is fixed by element (load balance by moving it is the
// next step).
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace shockdem::dem {

class Domain {
public:
    virtual ~Domain() = default;

    // Element-wise maximum over every process, in place: exact, so the result does not depend on the order in which
    // processes combine (a minimum is the maximum of the negated values, an "any" the maximum of 0/1).
    virtual void max_over_processes(std::span<double> v) const = 0;
    // Element-wise sum over every process, in place (diagnostics only: its rounding depends on the process count).
    virtual void sum_over_processes(std::span<double> v) const = 0;

    // The ghosts take their owners' positions and velocities (after the drift: the half-step velocities the damping
    // and the contact check read).
    virtual void update_ghost_kinematics(Particles& p) = 0;
    // Per-element arrays (each of size p.size()): the ghosts take their owners' values, all in one exchange.
    virtual void update_ghosts(std::span<std::vector<double>* const> fields) = 0;
    void update_ghosts(std::vector<double>& v) {
        std::vector<double>* one[1] = {&v};
        update_ghosts(one);
    }

    // Before a contact rebuild (collective): makes sure the ghosts include every element within `halo_m` in x of an
    // owned element at the current positions. Where they do not (on any process), replaces `p` by the owned elements
    // and the ghosts within a wider halo, in global order, and `bonds` by every bond with an owned end (local slots,
    // sorted by (i, j); damping to be filled by the caller), and returns true; else changes nothing and returns false.
    // Throws SolverError when a bonded partner of an owned element is beyond the halo.
    virtual bool rehalo(Particles& p, BondList& bonds, double halo_m) = 0;

    // Bonds broken this step (local slots of their ends, i < j): gone for good, also from the bonds a later rehalo
    // gives. (Both processes holding a bond between their elements break it in the same step: the same test on the
    // same bits.)
    virtual void bonds_broken(const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j) = 0;

    // The first process (rank 0): where whole-model output is gathered.
    virtual bool first() const = 0;
    // The whole model's slot of each local slot (increasing).
    virtual const std::vector<std::uint32_t>& global_slots() const = 0;
    // Collective: every process's values, concatenated in process order, on the first process (empty elsewhere).
    virtual std::vector<double> gather_to_first(const std::vector<double>& mine) const = 0;

    // Per local slot: 1 for the elements this process owns (integrates and reports), 0 for ghosts.
    virtual const std::vector<std::uint8_t>& owned() const = 0;

    // The minimum over processes (by the exact max).
    double min_over_processes(double v) const {
        double m = -v;
        max_over_processes(std::span<double>(&m, 1));
        return -m;
    }
    double max_over_processes(double v) const {
        max_over_processes(std::span<double>(&v, 1));
        return v;
    }
};

} // namespace shockdem::dem
