#pragma once
// The mirror wall (boundaries.hpp): element i against its image across x = xw, a pair of l = 2 (x_i - xw),
// l0 = 2 r_i and the element's own lambda, in compression only, through the pair kernel (pair_terms.hpp). The image is
// virtual, so element i takes the whole force, half the pair energy, half the virial and half the damping power (the
// other halves belong to the image); the damping coefficient is the pair's of the element and its image (reduced mass
// m / 2). Only the wall's candidates (ContactList::wall) are visited.
#include "dem/pair_terms.hpp"
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::dem {

// Adds the wall's force (and half its damping power) to the elements of `list`, after the gather.
template <class Law, class Damping>
void mirror_wall_forces(const Law& law, const Damping& damping, double h, const std::vector<std::uint32_t>& list, double xw,
                        Particles& p) {
    for (const std::uint32_t i : list) {
        const double dx = -2.0 * (p.x[i] - xw);
        const double l0 = 2.0 * p.radius[i], l0sq = l0 * l0, r2 = dx * dx;
        if (!(r2 < l0sq) || dx >= 0.0) continue;  // out of touch, or beyond the wall
        const PairContribution r = evaluate_pair<false>(damping, NoConduction{}, h, law.psi(r2 / l0sq, p.lambda[i]), dx,
                                                        0.0, r2, l0sq, -2.0 * p.vx[i], 0.0,
                                                        damping.against_wall(p.mass[i]), 0.0, 0.0);
        p.fx[i] -= r.f_over_r * dx;
        if constexpr (Damping::enabled) p.dissipated_power[i] += 0.5 * r.power;
    }
}

// The wall's half of the virial (into wxx) and of the pair energy (returned), for the diagnostics.
template <class Law, class Damping>
double mirror_wall_virial(const Law& law, const Damping& damping, double h, const std::vector<std::uint32_t>& list,
                          double xw, const Particles& p, std::vector<double>* wxx) {
    double energy = 0.0;
    for (const std::uint32_t i : list) {
        const double dx = -2.0 * (p.x[i] - xw);
        const auto r = evaluate_pair_with_energy<true>(law, damping, h, dx, 0.0, -2.0 * p.vx[i], 0.0, 2.0 * p.radius[i],
                                                       p.lambda[i], damping.against_wall(p.mass[i]));
        if (!r.touching || dx >= 0.0) continue;
        if (wxx) (*wxx)[i] += 0.5 * r.f_over_r * dx * dx;
        energy += 0.5 * r.energy;
    }
    return energy;
}

} // namespace shockdem::dem
