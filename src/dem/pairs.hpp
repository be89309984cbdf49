#pragma once
// Interacting pairs.
//  - Bonds: initial nearest neighbours inside one body, tension and compression. Permanent unless broken
//    (optional, a tensile strain from the deck); a broken bond acts no more from the step after its break (dead in
//    the list until the next contact rebuild removes it: BondList::dead) and the pair then interacts as a contact.
//  - Contacts: every other pair (different bodies, broken bonds, or non-bonded pairs of one body that come
//    close under strong compression) interacts in compression only. `ContactList` holds the candidate pairs
//    within r_i + r_j + skin found by the cell list; a pair exerts a force only while l < r_i + r_j.
//    Contacts carry no history (central force + central damping only), so the candidate list plus the
//    rebuild bookkeeping are the whole contact state.
//
//    Rebuild criterion (a per-element Verlet margin with a Galilean shift, and the near pairs' own gaps). At a
//    build every non-bonded pair closer than r_i + r_j + skin is a candidate; every other non-bonded pair within
//    the search range is a near pair, with a gap g_ij = l_ij - r_i - r_j >= skin, and element i has the reach
//    reach_i = min_j g_ij / 2 over its near pairs (half the search range without any); pairs beyond the range
//    have gaps of at least the range. A pair closes by at most e_i + e_j, e_i = |D_i - c| + growth_i for the
//    displacements D since the build and ANY common vector c (the centre of the displacements' bounding box at
//    the check). So no new contact can have formed while
//      - every element keeps e_i below the far reach (half the search range): no pair beyond the range, and
//      - a near pair closes only if an end has e_i >= reach_i: the elements past half their reach are hot, and
//        the near pairs with a hot end are checked on their gaps now.
//    A near pair closer than the skin at a check joins the candidates there (as a rebuild would make it: a
//    candidate needs no reach), so a list lasts until a body's relative motion uses up the far reach, not
//    until the smallest gap of a grain boundary is half used. In a lattice the nearest non-bonded neighbours
//    sit sqrt3 d apart, beyond the range of 0.7 d: no near pairs, reach 0.35 d. `travel` (sum of max |v| dt
//    since the last check) gates the exact check: while travel + growth < the slack left at that check (the
//    smallest of reach_i - e_i, far reach - e_i for the hot elements, half the checked gaps, the wall gaps)
//    nothing can have happened. A mirror wall is a fixed plane: its criterion is on positions, not on
//    displacements (contact_search.hpp), so the shift serves a body moving into it too.
#include "core/heap_bytes.hpp"
#include "core/parallel.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace shockdem::dem {

// Removes the entries of v at `positions` (increasing, distinct), the others kept in order: the runs between removed
// entries move down (memmove), one pass however many are removed.
template <class T, class Index>
void erase_positions(std::vector<T>& v, const std::vector<Index>& positions) {
    if (positions.empty()) return;
    std::size_t w = positions[0];
    for (std::size_t k = 0; k < positions.size(); ++k) {
        const std::size_t from = std::size_t{positions[k]} + 1;
        const std::size_t to = k + 1 < positions.size() ? std::size_t{positions[k + 1]} : v.size();
        std::copy(v.begin() + static_cast<std::ptrdiff_t>(from), v.begin() + static_cast<std::ptrdiff_t>(to),
                  v.begin() + static_cast<std::ptrdiff_t>(w));
        w += to - from;
    }
    v.resize(w);
}

// Which pairs each element takes part in, derived from a pair list sorted by its first element (not state: rebuilt
// whenever the list changes):
//  - start: CSR offsets by first element (start[i] .. start[i+1] are i's own pairs, contiguous);
//  - ends: per element (ends[end_start[i] .. end_start[i+1]]) every pair it is an end of, in increasing pair index, as
//    (pair << 1) | side with side 1 where the element is the pair's second. In a list sorted by first element the
//    pairs an element is second of come first (their first elements are lower). The force pass's gather and J sum
//    each element's pairs in this order (force_pass.hpp).
struct PairIndex {
    std::vector<std::uint32_t> start;      // size n + 1
    std::vector<std::uint32_t> end_start;  // size n + 1
    std::vector<std::uint32_t> ends;       // size 2 x pairs
    static std::uint32_t pair_of(std::uint32_t end) { return end >> 1; }
    static bool is_second(std::uint32_t end) { return (end & 1u) != 0; }
    void build(const std::vector<std::uint32_t>& I, const std::vector<std::uint32_t>& J, std::size_t n) {
        start.assign(n + 1, 0);
        for (const std::uint32_t i : I) ++start[i + 1];
        for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
        build_ends(I, J, n);
    }
    // ends and end_start alone (start is up to date).
    void build_ends(const std::vector<std::uint32_t>& I, const std::vector<std::uint32_t>& J, std::size_t n) {
        end_start.assign(n + 1, 0);
        for (std::size_t e = 0; e < I.size(); ++e) {
            ++end_start[I[e] + 1];
            ++end_start[J[e] + 1];
        }
        for (std::size_t k = 0; k < n; ++k) end_start[k + 1] += end_start[k];
        ends.resize(2 * I.size());
        fill_.assign(end_start.begin(), end_start.end() - 1);
        for (std::size_t e = 0; e < I.size(); ++e) {
            const auto end = static_cast<std::uint32_t>(e << 1);
            ends[fill_[I[e]]++] = end;
            ends[fill_[J[e]]++] = end | 1u;
        }
    }

    // After pairs were removed from the list (compacted, the others kept in order): what build() of the new list gives,
    // in a few streaming passes instead of a scatter. removed: their indices in the old list, increasing; first and
    // second: their elements (first increases too: the list is sorted by first element). A pair's new index is its old
    // one less the removed pairs below it; each element's ends keep their order.
    void remove_pairs(const std::vector<std::uint32_t>& removed, const std::vector<std::uint32_t>& first,
                      const std::vector<std::uint32_t>& second) {
        const std::size_t k = removed.size(), n = start.size() - 1;
        if (k == 0) return;
        // start[x] loses the removed pairs whose first element is below x.
        for (std::size_t x = first[0] + 1, m = 0; x <= n; ++x) {
            while (m < k && first[m] < x) ++m;
            start[x] -= static_cast<std::uint32_t>(m);
        }
        // Where the removed pairs' two ends are (in their elements' few ends), before renumbering.
        drop_.clear();
        const auto find_end = [&](std::uint32_t element, std::uint32_t end) {
            for (std::uint32_t q = end_start[element]; q < end_start[element + 1]; ++q)
                if (ends[q] == end) {
                    drop_.push_back(q);
                    return;
                }
        };
        for (std::size_t m = 0; m < k; ++m) {
            find_end(first[m], removed[m] << 1);
            find_end(second[m], (removed[m] << 1) | 1u);
        }
        std::sort(drop_.begin(), drop_.end());
        // Renumber: the pairs above removed pair r move down by one, r taken from the largest down. An end whose pair P
        // is above r_m after the larger removed pairs moved it was above it before (the c removed pairs in (r_m, P) are
        // distinct integers, so P - c > r_m), and one below stays (c = 0): each pass compares against one r.
        // Every entry on its own: in parallel for a large list (the same result for any thread count).
        std::uint32_t* e = ends.data();
        const long ne = static_cast<long>(ends.size());
        for (std::size_t m = k; m-- > 0;) {
            const std::uint32_t above = 2u * removed[m] + 1u;  // an end (P << 1 | side) with P > r is > 2 r + 1
#pragma omp parallel for schedule(static) if (n >= min_parallel_elements())
            for (long q = 0; q < ne; ++q) e[q] -= static_cast<std::uint32_t>(e[q] > above) << 1;
        }
        // Drop the removed ends: end_start[x] loses those of the elements below x (positions below its old value).
        for (std::size_t x = 0, d = 0; x <= n; ++x) {
            while (d < drop_.size() && drop_[d] < end_start[x]) ++d;
            end_start[x] -= static_cast<std::uint32_t>(d);
        }
        erase_positions(ends, drop_);
    }

    std::size_t memory_bytes() const { return heap_bytes(start, end_start, ends, fill_, drop_); }

private:
    std::vector<std::uint32_t> fill_;  // build scratch (kept: a list rebuilt every few steps allocates nothing)
    std::vector<std::uint32_t> drop_;  // remove_pairs scratch
};

struct BondList {
    std::vector<std::uint32_t> i, j;  // i < j, sorted by (i, j) for locality
    std::vector<double> damping;      // c_n [N s/m]: damping fraction * pair's critical damping 2 sqrt(k0 m_ij)
    std::vector<double> ref_dx, ref_dy;  // x_j - x_i in the reference (initial) configuration, minimum image [m]
    // Plastic relaxation (plastic_relaxation.hpp) only, else both empty: the bond's plastic log-stretch e_b and its
    // rest-length factor xi_b = exp(e_b); the rest length is l0 = (r_i + r_j) xi_b. Empty: l0 = r_i + r_j (the
    // default model; every pass then runs its unchanged code).
    std::vector<double> plastic_strain, rest_factor;
    PairIndex index;                     // derived (Simulation keeps it current)
    // Broken bonds not yet removed (increasing; empty outside a stepping call). A bond breaks in most steps of a
    // polycrystal impact, a few at a time, and removing it compacts every per-bond array and renumbers the index: a
    // serial pass over the whole list each time. So a broken bond stays in the arrays, dead, until the next contact
    // rebuild (or the end of the stepping call) removes all of them in one pass. While dead it must act as absent:
    // the passes that run between break and removal (forces, J, the model-work ledger) give its pair terms exactly
    // zero or skip it, so the sums are those of the compacted list, bit for bit (adding +0.0 to a sum that started at
    // +0.0 changes no bit). Passes that do not handle dead bonds require none (require_no_dead()).
    std::vector<std::uint32_t> dead;
    std::size_t size() const { return i.size(); }
    bool plastic() const { return !rest_factor.empty(); }
    bool is_dead(std::uint32_t b) const { return !dead.empty() && std::binary_search(dead.begin(), dead.end(), b); }
    // For the passes that iterate the bonds themselves and do not skip dead ones (plastic relaxation, the thermal
    // forces, pair diagnostics, the contact search's build).
    void require_no_dead(const char* pass) const {
        if (!dead.empty())
            throw std::logic_error(std::string(pass) + ": the bond list holds broken bonds not yet removed (a stepping "
                                                        "pass that does not skip them)");
    }
    std::size_t memory_bytes() const {
        return heap_bytes(i, j, damping, ref_dx, ref_dy, plastic_strain, rest_factor, dead) + index.memory_bytes();
    }
    // xi_b of bond b (1 without plastic relaxation).
    double rest_factor_of(std::size_t b) const { return rest_factor.empty() ? 1.0 : rest_factor[b]; }
    void clear() {
        i.clear(); j.clear(); damping.clear(); ref_dx.clear(); ref_dy.clear();
        plastic_strain.clear(); rest_factor.clear(); dead.clear();
    }
};

struct ContactList {
    std::vector<std::uint32_t> i, j;   // candidate pairs, i < j, not bonded
    std::vector<std::uint32_t> wall;   // elements within the skin of the mirror wall at the build (empty without one)
    std::vector<double> radius_ref;    // radii at the last rebuild (radius growth counts toward the margin)
    std::vector<double> x_ref, y_ref;  // positions at the last rebuild
    std::vector<double> reach;         // allowed displacement of each element [m]
    std::vector<std::uint32_t> near_i, near_j;  // the other non-bonded pairs within the search range at the build
    double min_reach = 0.0;            // smallest reach [m]
    double far_reach = 0.0;            // half the search range of the build [m]
    double slack = 0.0;                // what the gate may spend until the next exact check [m]
    double travel = 0.0;               // bound of any element's displacement since the last check [m]
    std::int64_t builds = 0;           // number of rebuilds so far (diagnostic)
    std::int64_t promoted = 0;         // near pairs made candidates between rebuilds so far (diagnostic)
    PairIndex index;                   // derived (rebuilt with the list)
    std::size_t size() const { return i.size(); }
    std::size_t memory_bytes() const {
        return heap_bytes(i, j, wall, radius_ref, x_ref, y_ref, reach, near_i, near_j) + index.memory_bytes();
    }
};

} // namespace shockdem::dem
