#pragma once
// The contact candidates of the DEM (pairs.hpp, ContactList): when to rebuild them and how.
//
// Rebuild: a half search (pairs i < j) over a cell grid (cell_list.hpp) in fixed blocks of elements, each block
// collecting its candidates and its near pairs in search order; blocks are joined in order, so the lists are a
// serial search's for any thread count. A non-bonded pair closer than the skin (surface to surface) is a
// candidate; every other non-bonded pair within the search range is a near pair and lowers both elements' reach
// (half the smallest such gap). Minima are exact in any order, so the reaches do not depend on the thread count
// either.
//
// Staleness (pairs.hpp has the argument): the list stays valid while every element keeps
//   e_i = |D_i - c| + growth_i < far reach (half the search range)   (D_i its displacement since the build, c any
//                                         common vector: the centre of the displacements' bounding box at the check)
// and every near pair with an end past half its reach (e_i >= reach_i / 2: hot) keeps a positive gap; a near pair
// with a hot end closer than the skin becomes a candidate at the check (no rebuild). With a mirror wall, every
// element that was not a wall candidate at the build keeps off the wall:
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
#include "dem/domain.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::dem {

struct ContactSearchParams {
    double skin = 0.0;   // a non-bonded pair closer than this (surface to surface) is a candidate [m]
    double range = 0.0;  // pairs within this gap set the reaches (>= skin) [m]
    WallParams wall;     // a mirror wall has its own candidates (ContactList::wall)
    // A decomposed simulation (domain.hpp; null: one process): the pairs of two ghosts are left out (their ghosts'
    // pairs to elements beyond the ghost layer are missing, so they are no one's to decide on), the ghosts' reaches
    // come from their owners, and every decision (the gate, the check, the reaches' minimum) is taken over all
    // processes; the grid is cut in the whole model's frame (rebuild only).
    Domain* domain = nullptr;
    GridFrame frame;
};

class ContactSearch {
public:
    // The search range for nominal diameter d: max(skin, margin d), limited in a periodic box so that no pair is in
    // range through two images (2 (2 r_max + range) <= Ly).
    static double range_for(const Particles& p, const Box& box, double skin, double margin);
    static double range_for(double r_max, const Box& box, double skin, double margin);  // r_max: the largest radius

    // Rebuilds `c` from the current positions and radii. bonds: sorted by i with i < j; bond_start: their CSR offsets
    // (bonded pairs are never candidates).
    void rebuild(const Particles& p, const Box& box, const BondList& bonds, const std::vector<std::uint32_t>& bond_start,
                 const ContactSearchParams& s, ContactList& c);

    // True when `c` may miss a pair (or wall contact) that touches now; otherwise records the slack left (the
    // gate's budget until the next exact check), after moving the near pairs that came closer than the skin to the
    // candidates (their index rebuilt). radii_may_change: radius growth since the build counts against the reaches.
    bool stale(const Particles& p, const Box& box, const ContactSearchParams& s, bool radii_may_change, ContactList& c);


    // Adds pairs (i < j, each not yet a candidate) to the candidates, keeping the list sorted by i (a new pair goes
    // after the existing pairs of its i); the caller rebuilds the list's index.
    static void add_pairs(const std::vector<std::uint32_t>& i, const std::vector<std::uint32_t>& j, ContactList& c);

    std::size_t memory_bytes() const {
        std::size_t b = grid_.memory_bytes() + heap_bytes(blocks_, far_gap_, hot_);
        for (const Block& k : blocks_) b += heap_bytes(k.i, k.j, k.near_i, k.near_j, k.per_element, k.wall);
        return b;
    }

private:
    // The near pairs with a hot end that are closer than the skin now join the candidates (the list stays sorted by
    // i; its index is rebuilt) and leave the near list. owned (a decomposed simulation's; else null): ContactList::
    // promoted counts the pairs whose first end is owned (each pair on one process).
    static void promote_near_pairs(const Particles& p, const Box& box, double skin, const std::uint8_t* hot,
                                   const std::uint8_t* owned, ContactList& c);
    // One block of the search: its candidate pairs in search order, how many of them each of its elements leads
    // (for the CSR offsets), its wall candidates and its smallest reach.
    struct Block {
        std::vector<std::uint32_t> i, j, near_i, near_j, per_element, wall;
        double min_reach = 0.0;
    };
    // Storage kept between rebuilds (no large allocation per rebuild; the grid is rebuilt before it is read).
    CellGrid grid_;
    std::vector<Block> blocks_;
    std::vector<double> far_gap_;
    std::vector<std::uint8_t> hot_;  // the exact check's per-element flags: past its reach, within the far reach
};

} // namespace shockdem::dem
