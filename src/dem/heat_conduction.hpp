#pragma once
// Heat conduction between touching elements: a pair term evaluated inside the force pass (as LAMMPS GRANULAR's heat
// sub-model; pair_terms.hpp), not a second sweep over the pairs. Study Eqs. 5-6:
//     Q_ij = kappa (T_j - T_i) / d_ij * A_ij      [W into element i],
// with A_ij = w_ij h the contact area (contact width w_ij times the element thickness h).
//
// Contact width. Discs of a triangular lattice stand for its hexagonal (Voronoi) cells, and heat crosses the
// cell edge shared by two neighbours: w = l / sqrt3 for neighbours a distance l apart. Then the pair
// conductance G = kappa w h / l = kappa h / sqrt3 does not depend on l, and the lattice conducts exactly as a
// continuum of conductivity kappa: for a uniform gradient g along any direction, each site's three bonds
// (angles theta, theta + 60, theta + 120) carry Q_b = G g l cos(theta_b), and the flux density
// (1 / (A_cell h)) sum_b Q_b l cos(theta_b) = G g l^2 (3/2) / ((sqrt3/2) l^2 h) = sqrt3 G g / h = kappa g.
// (tests/dem/test_heat_conduction.cpp checks a temperature mode against this network's exact sum and Fourier's
// law.) The same conductance is used for contacts while they touch; the mirror wall is adiabatic.
//
// Nothing here knows about iron: kappa comes from the material through the coupling's parameters.
#include <cmath>

namespace shockdem::dem {

struct FourierConduction {
    static constexpr bool enabled = true;  // a pair term (pair_terms.hpp); NoConduction is the absent one
    double conductance_W_K = 0.0;  // G = kappa h / sqrt3, the same for every touching pair

    static FourierConduction for_lattice(double kappa_W_mK, double thickness_m) {
        return {kappa_W_mK * thickness_m / std::sqrt(3.0)};
    }
    bool active() const { return conductance_W_K > 0.0; }  // conductance 0: the simulation leaves the term out
    // Heat flow into i from j [W].
    double heat_flow(double T_i, double T_j) const { return conductance_W_K * (T_j - T_i); }
};

} // namespace shockdem::dem
