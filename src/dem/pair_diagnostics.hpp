#pragma once
// The pair sums of the diagnostics (diagnostics.hpp: virial stress, potential energy), through the pair kernel with
// energy (pair_terms.hpp), serially: they run at output times only, and one summation order serves every thread count.
// Pairs are visited by first element (bonds, then contacts, then the mirror wall), each element's pairs in list order.
#include "dem/bond_law.hpp"
#include "dem/boundaries.hpp"
#include "dem/box.hpp"
#include "dem/force_evaluation.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <vector>

namespace shockdem::dem {

struct PairScene {
    const Box& box;
    const BondList& bonds;  // with its index
    const ContactList& contacts;
    const WallParams& wall;
    // A decomposed simulation's owned elements (domain.hpp; null: every element): the potential energy counts half
    // of a pair per owned end, the wall's term for owned elements only.
    const std::uint8_t* owned = nullptr;
};

// The potential energy of every bond, touching contact and the wall (its half) [J].
double pair_potential_energy(const BondLaw& law, double h, const Particles& p, const PairScene& s);

// Per element 1/2 sum_j F_ij l_ij n n^T (the virial stress times the element's area h A_i), F the pair's whole
// central force (elastic and damping, with the terms' damping), into wxx, wyy, wxy (sized and zeroed here).
void pair_virial_sums(const BondLaw& law, const ForceTerms& terms, const Particles& p, const PairScene& s,
                      std::vector<double>& wxx, std::vector<double>& wyy, std::vector<double>& wxy);

// One pair's share of the virial sums: (xx, yy, xy) to each of its elements i and j.
inline void add_to_both_ends(std::size_t i, std::size_t j, double xx, double yy, double xy, std::vector<double>& wxx,
                             std::vector<double>& wyy, std::vector<double>& wxy) {
    wxx[i] += xx;
    wxx[j] += xx;
    wyy[i] += yy;
    wyy[j] += yy;
    wxy[i] += xy;
    wxy[j] += xy;
}

} // namespace shockdem::dem
