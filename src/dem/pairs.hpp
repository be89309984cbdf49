#pragma once
// Interacting pairs.
//  - Bonds: initial nearest neighbours inside one body, tension and compression. Permanent unless broken
//    (optional, a tensile strain from the deck); a broken bond is removed from the list and the pair then
//    interacts as a contact.
//  - Contacts: every other pair (different bodies, broken bonds, or non-bonded pairs of one body that come
//    close under strong compression) interacts in compression only. `ContactList` holds the candidate pairs
//    within r_i + r_j + skin found by the cell list; a pair exerts a force only while l < r_i + r_j.
//    Contacts carry no history (central force + central damping only), so the candidate list plus the
//    rebuild bookkeeping are the whole contact state.
//    Rebuild criterion: `travel` is an upper bound of how far any element moved since the last build (the sum
//    over steps of max_i |v_i| dt); with radius growth since the build, a pair can have closed by at most
//    2 travel + 2 max growth, so the list is rebuilt when that exceeds the skin.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace shockdem::dem {

struct BondList {
    std::vector<std::uint32_t> i, j;  // i < j, sorted by (i, j) for locality
    std::vector<double> damping;      // c_n [N s/m]: damping fraction * pair's critical damping 2 sqrt(k0 m_ij)
    std::vector<double> ref_dx, ref_dy;  // x_j - x_i in the reference (initial) configuration, minimum image [m]
    std::size_t size() const { return i.size(); }
    void clear() { i.clear(); j.clear(); damping.clear(); ref_dx.clear(); ref_dy.clear(); }
};

struct ContactList {
    std::vector<std::uint32_t> i, j;   // candidate pairs, i < j, not bonded
    std::vector<std::uint32_t> wall;   // elements within reach of the mirror wall (empty without one)
    std::vector<double> radius_ref;    // radii at the last rebuild (radius growth counts toward the skin)
    double travel = 0.0;               // bound of any element's displacement since the last rebuild [m]
    std::int64_t builds = 0;           // number of rebuilds so far (diagnostic)
    std::size_t size() const { return i.size(); }
};

} // namespace shockdem::dem
