#include "dem/pair_diagnostics.hpp"

#include "dem/mirror_wall.hpp"
#include "dem/pair_terms.hpp"

#include <cmath>
#include <limits>

namespace shockdem::dem {
namespace {

// visit(i, j, pair) for every pair of one list (touching contacts only; no dead bond), with the pair kernel's force and
// energy.
// Bonds read their stored damping coefficient, contacts take it from their masses. rest_factor (bonds under plastic
// relaxation, else nullptr): the rest length is (r_i + r_j) rest_factor[b].
template <bool CompressionOnly, class Law, class Damping, class List, class Visit>
void for_each_pair(const Law& law, const Damping& damping, double h, const Particles& p, const Box& box,
                   const List& list, const double* bond_damping, Visit&& visit, const double* rest_factor = nullptr) {
    const double L = box.periodic_y ? box.Ly() : 0.0;
    const double halfL = box.periodic_y ? 0.5 * L : std::numeric_limits<double>::infinity();
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::uint32_t b = list.index.start[i]; b < list.index.start[i + 1]; ++b) {
            if constexpr (!CompressionOnly)
                if (list.is_dead(b)) continue;  // broken, not yet removed: absent (pairs.hpp)
            const std::uint32_t j = list.j[b];
            const double dx = p.x[j] - p.x[i];
            const double dy = min_image_y(p.y[j] - p.y[i], L, halfL);
            double c = 0.0;
            if constexpr (Damping::enabled) c = CompressionOnly ? damping.of_masses(p.mass[i], p.mass[j]) : bond_damping[b];
            const auto r = evaluate_pair_with_energy<CompressionOnly>(law, damping, h, dx, dy, p.vx[j] - p.vx[i],
                                                                      p.vy[j] - p.vy[i],
                                                                      rest_factor ? (p.radius[i] + p.radius[j]) * rest_factor[b]
                                                                                  : p.radius[i] + p.radius[j],
                                                                      0.5 * (p.lambda[i] + p.lambda[j]), c);
            if (!r.touching) continue;
            visit(i, j, dx, dy, r);
        }
    }
}

} // namespace

double pair_potential_energy(const BondLaw& law, double h, const Particles& p, const PairScene& s) {
    double e = 0.0;
    std::visit(
        [&](const auto& l) {
            const std::uint8_t* own = s.owned;
            const auto add = [&](std::size_t i, std::uint32_t j, double, double, const PairEvaluation& r) {
                e += own ? 0.5 * (own[i] + own[j]) * r.energy : r.energy;
            };
            for_each_pair<false>(l, NoDamping{}, h, p, s.box, s.bonds, nullptr, add,
                                 s.bonds.plastic() ? s.bonds.rest_factor.data() : nullptr);
            for_each_pair<true>(l, NoDamping{}, h, p, s.box, s.contacts, nullptr, add);
            if (s.wall.kind == WallKind::Mirror) {
                std::vector<std::uint32_t> owned_wall;
                for (const std::uint32_t w : s.contacts.wall)
                    if (!own || own[w]) owned_wall.push_back(w);
                e += mirror_wall_virial(l, NoDamping{}, h, own ? owned_wall : s.contacts.wall, s.wall.x, p, nullptr);
            }
        },
        law);
    return e;
}

void pair_virial_sums(const BondLaw& law, const ForceTerms& terms, const Particles& p, const PairScene& s,
                      std::vector<double>& wxx, std::vector<double>& wyy, std::vector<double>& wxy) {
    const std::size_t n = p.size();
    wxx.assign(n, 0.0);
    wyy.assign(n, 0.0);
    wxy.assign(n, 0.0);
    const double h = terms.thickness;
    const auto run = [&](const auto& l, const auto& damping) {
        // 1/2 F l n n for each element of the pair
        const auto add = [&](std::size_t i, std::uint32_t j, double dx, double dy, const PairEvaluation& r) {
            const double xx = 0.5 * r.f_over_r * dx * dx, yy = 0.5 * r.f_over_r * dy * dy, xy = 0.5 * r.f_over_r * dx * dy;
            add_to_both_ends(i, j, xx, yy, xy, wxx, wyy, wxy);
        };
        for_each_pair<false>(l, damping, h, p, s.box, s.bonds, s.bonds.damping.data(), add,
                             s.bonds.plastic() ? s.bonds.rest_factor.data() : nullptr);
        for_each_pair<true>(l, damping, h, p, s.box, s.contacts, nullptr, add);
        if (s.wall.kind == WallKind::Mirror) mirror_wall_virial(l, damping, h, s.contacts.wall, s.wall.x, p, &wxx);
    };
    std::visit(
        [&](const auto& l) {
            if (terms.damping_fraction > 0.0) run(l, CentralDamping{terms.damping_fraction * 2.0 * std::sqrt(terms.rest_stiffness)});
            else run(l, NoDamping{});
        },
        law);
}

} // namespace shockdem::dem
