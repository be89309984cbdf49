#include "dem/force_evaluation.hpp"

#include "core/parallel.hpp"
#include "dem/force_pass.hpp"
#include "dem/mirror_wall.hpp"
#include "dem/simd_kernels.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

namespace shockdem::dem {
namespace {


detail::PairPassState pass_state(const ForceScene& s, const Particles& p, double h) {
    const bool per = s.box.periodic_y;
    return {p.x.data(),        p.y.data(),    p.vx.data(),
            p.vy.data(),       p.radius.data(), p.lambda.data(),
            p.mass.data(),     p.temperature.data(),
            per ? s.box.Ly() : 0.0, per ? 0.5 * s.box.Ly() : std::numeric_limits<double>::infinity(), h};
}

// The law's psi for a pair: the unmixed default law is its parent table (the hot path); a mixed evaluation takes the
// pairs' mean lambda; any other law its parent phase. f(psi, table, mixed_law): table is the ForceTable the AVX-512 bond
// pass may run (nullptr: the scalar pass), mixed_law the law that pass mixes with.
template <class Law, class F>
void with_psi(const Law& law, const double* lam, bool mixed, F&& f) {
    const bool simd = detail::simd_bond_pass_available();
    const auto mixed_psi = [&law, lam](double q, std::uint32_t i, std::uint32_t j) { return law.psi(q, 0.5 * (lam[i] + lam[j])); };
    if constexpr (std::is_same_v<Law, UniaxialTabulatedBond>) {
        if (mixed) {
            f(mixed_psi, simd && law.has_product() ? &law.parent_force() : nullptr, law.has_product() ? &law : nullptr);
            return;
        }
        const ForceTable& t = law.parent_force();
        f([&t](double q, std::uint32_t, std::uint32_t) { return t.psi(q); }, simd ? &t : nullptr, nullptr);
    } else {
        if (mixed) f(mixed_psi, nullptr, nullptr);
        else f([&law](double q, std::uint32_t, std::uint32_t) { return law.psi(q, 0.0); }, nullptr, nullptr);
    }
}

} // namespace

// f(damping, conduction) with the evaluation's terms as concrete types.
template <class F>
void ForceEvaluation::with_terms(F&& f) const {
    const bool damped = terms_.damping_fraction > 0.0, heat = terms_.conduction.active();
    const CentralDamping damping{terms_.damping_fraction * 2.0 * std::sqrt(terms_.rest_stiffness)};
    if (damped) {
        if (heat) f(damping, terms_.conduction);
        else f(damping, NoConduction{});
    } else {
        if (heat) f(NoDamping{}, terms_.conduction);
        else f(NoDamping{}, NoConduction{});
    }
}

void ForceEvaluation::compute(const BondLaw& law_v, const ForceScene& s, Particles& p) {
    const std::size_t n = p.size(), nb = s.bonds.size(), nc = s.contacts.size();
    const bool damped = terms_.damping_fraction > 0.0, heat = terms_.conduction.active();
    bond_g_.resize(2 * nb);
    contact_g_.resize(2 * nc);
    bond_pw_.resize(damped ? nb : 0);
    contact_pw_.resize(damped ? nc : 0);
    bond_hq_.resize(heat ? nb : 0);
    contact_hq_.resize(heat ? nc : 0);
    const detail::PairPassState st = pass_state(s, p, terms_.thickness);
    chunk_max_q_.resize((nb + detail::kQChunk - 1) / detail::kQChunk);  // every chunk is written by the bond pass
    const detail::PairSet bset{&s.bonds.index, {bond_g_.data(), bond_pw_.data(), bond_hq_.data(), chunk_max_q_.data()}, nb};
    const detail::PairSet cset{&s.contacts.index, {contact_g_.data(), contact_pw_.data(), contact_hq_.data()}, nc};
    const detail::GatherOut gout{p.fx.data(), p.fy.data(), p.dissipated_power.data(), p.heat_power.data()};
    const double l0_u = 2.0 * s.uniform_radius, inv_l0sq_u = s.uniform_radius > 0.0 ? 1.0 / (l0_u * l0_u) : 0.0;
    const bool par = n >= min_parallel_elements();  // below, one thread runs the same passes (same result)
    const bool plastic = s.bonds.plastic();
    std::visit(
        [&](const auto& law) {
            with_terms([&](const auto& damping, const auto& conduction) {
                using D = std::decay_t<decltype(damping)>;
                using C = std::decay_t<decltype(conduction)>;
                with_psi(law, p.lambda.data(), s.mixed, [&](const auto& psi, const ForceTable* table, const UniaxialTabulatedBond* mixed_law) {
                    detail::BondPassArgs simd{nb, s.bonds.i.data(), s.bonds.j.data(), s.bonds.damping.data(), l0_u,
                                              inv_l0sq_u, terms_.conduction.conductance_W_K,
                                              table ? table->view() : ForceTable::View{}, st, bset.r};
                    if (mixed_law) {
                        simd.product = mixed_law->product_force().view();
                        simd.mixed_psi = [](const void* l, double q, double lam) {
                            return static_cast<const UniaxialTabulatedBond*>(l)->psi(q, lam);
                        };
                        simd.law = mixed_law;
                        // Its lambda stack for the kernel's own interpolation (the pass's buffers outlive it).
                        const std::size_t nl = mixed_law->lambda_intervals();
                        lambda_nodes_.resize(nl + 1);
                        for (std::size_t k = 0; k <= nl; ++k) lambda_nodes_[k] = mixed_law->lambda_node_force(k).view().c;
                        simd.stack = {nl, lambda_nodes_.data(),
                                      (nl > 1 ? mixed_law->lambda_node_force(1) : mixed_law->parent_force()).view()};
                    }
#pragma omp parallel if (par)
                    {
                        // Plastic rest lengths: the scalar pass (the AVX-512 kernel serves the default law's
                        // unmixed table only, and Option A, the law plastic relaxation is meant for, has none).
                        if (plastic)
                            detail::pair_pass<false, true>(nb, s.bonds.i.data(), s.bonds.j.data(), s.bonds.damping.data(),
                                                           damping, conduction, l0_u, inv_l0sq_u, psi, st, bset.r,
                                                           s.bonds.rest_factor.data());
                        else if (table) detail::bond_pass_avx512<D, C>(simd);
                        else detail::pair_pass<false>(nb, s.bonds.i.data(), s.bonds.j.data(), s.bonds.damping.data(),
                                                      damping, conduction, l0_u, inv_l0sq_u, psi, st, bset.r);
                        detail::pair_pass<true>(nc, s.contacts.i.data(), s.contacts.j.data(), nullptr, damping, conduction,
                                                0.0, 0.0, psi, st, cset.r);
#pragma omp barrier
                        // A dead bond's terms are zero: every element's sums are those without it, to the bit
                        // (pairs.hpp, BondList::dead).
                        if (!s.bonds.dead.empty()) {
#pragma omp single
                            for (const std::uint32_t b : s.bonds.dead) {
                                bond_g_[2 * std::size_t{b}] = bond_g_[2 * std::size_t{b} + 1] = 0.0;
                                if (damped) bond_pw_[b] = 0.0;
                                if (heat) bond_hq_[b] = 0.0;
                            }
                        }
                        detail::gather<D, C>(n, bset, cset, gout);
                    }
                });
            });
        },
        law_v);
    // After the gather: one entry per element, so its force adds to the gathered sum in a fixed order.
    if (s.wall.kind == WallKind::Mirror)
        std::visit(
            [&](const auto& law) {
                with_terms([&](const auto& damping, const auto&) {
                    mirror_wall_forces(law, damping, terms_.thickness, s.contacts.wall, s.wall.x, p);
                });
            },
            law_v);
}

} // namespace shockdem::dem
