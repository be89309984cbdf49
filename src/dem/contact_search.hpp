#pragma once
// The contact candidates of the DEM (pairs.hpp, ContactList): when to rebuild them and how.
//
// Rebuild: a half search (pairs i < j) over a cell grid (cell_list.hpp) in fixed blocks of elements, each block
// collecting its candidates in search order; blocks are joined in order, so the list is a serial search's for any
// thread count. A non-bonded pair closer than the skin (surface to surface) is a candidate; every other non-bonded
// pair within the search range lowers both elements' reach (half the smallest such gap). Minima are exact in any
// order, so the reaches do not depend on the thread count either.
//
// Staleness (pairs.hpp has the argument): the list stays valid while every element keeps
//   |D_i - c| + growth_i < reach_i        (pairs; D_i its displacement since the build, c any common vector:
//                                          the centre of the displacements' bounding box at the check)
// and, with a mirror wall, every element that was not a wall candidate at the build keeps off the wall:
//   x_i - r_i - x_wall > 0.
// The wall is a fixed plane, so it is checked on the elements' own positions, not on displacements: a body moving
// rigidly into the wall (the polycrystal impact) keeps its pair list valid through the shift (its elements do not
// move relative to each other), where a criterion on absolute displacements rebuilt every few steps. Since the last
// exact check no element moved more than `travel`, so nothing can have happened while travel + growth stays below
// the slack left at that check (the gate).
//
// Broken bonds (Simulation::break_bonds) become candidates at once (add_pairs): a candidate needs no reach, so the
// list stays valid without a search.
#include "dem/boundaries.hpp"
#include "dem/box.hpp"
#include "dem/cell_list.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::dem {

struct ContactSearchParams {
    double skin = 0.0;   // a non-bonded pair closer than this (surface to surface) is a candidate [m]
    double range = 0.0;  // pairs within this gap set the reaches (>= skin) [m]
    WallParams wall;     // a mirror wall has its own candidates (ContactList::wall)
};

class ContactSearch {
public:
    // The search range for nominal diameter d: max(skin, margin d), limited in a periodic box so that no pair is in
    // range through two images (2 (2 r_max + range) <= Ly).
    static double range_for(const Particles& p, const Box& box, double skin, double margin);

    // Rebuilds `c` from the current positions and radii. bonds: sorted by i with i < j; bond_start: their CSR offsets
    // (bonded pairs are never candidates).
    void rebuild(const Particles& p, const Box& box, const BondList& bonds, const std::vector<std::uint32_t>& bond_start,
                 const ContactSearchParams& s, ContactList& c);

    // True when `c` may miss a pair (or wall contact) that touches now; otherwise records the slack left (the
    // gate's budget until the next exact check). radii_may_change: radius growth since the build counts against the
    // reaches.
    bool stale(const Particles& p, const Box& box, const ContactSearchParams& s, bool radii_may_change, ContactList& c);


    // Adds pairs (i < j, each not yet a candidate) to the candidates, keeping the list sorted by i (a new pair goes
    // after the existing pairs of its i); the caller rebuilds the list's index.
    static void add_pairs(const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j, ContactList& c);

    std::size_t memory_bytes() const {
        std::size_t b = grid_.memory_bytes() + heap_bytes(blocks_, far_gap_);
        for (const Block& k : blocks_) b += heap_bytes(k.i, k.j, k.per_element, k.wall);
        return b;
    }

private:
    // One block of the search: its candidate pairs in search order, how many of them each of its elements leads
    // (for the CSR offsets), its wall candidates and its smallest reach.
    struct Block {
        std::vector<std::uint32_t> i, j, per_element, wall;
        double min_reach = 0.0;
    };
    // Storage kept between rebuilds (no large allocation per rebuild; the grid is rebuilt before it is read).
    CellGrid grid_;
    std::vector<Block> blocks_;
    std::vector<double> far_gap_;
};

} // namespace shockdem::dem
