#include "dem/simulation.hpp"

#include "core/error.hpp"
#include "dem/block_sum.hpp"
#include "dem/cell_list.hpp"
#include "dem/force_pass.hpp"
#include "dem/pair_kernel.hpp"
#include "dem/simd_kernels.hpp"
#include "dem/threads.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace shockdem::dem {

using detail::pair_interaction;

namespace {

// Optional per-element accumulators of the diagnostics pass (virial sums and energy).
struct VirialSums {
    std::vector<double>* wxx = nullptr;  // sum over pairs of 1/2 F l n n (per element)
    std::vector<double>* wyy = nullptr;
    std::vector<double>* wxy = nullptr;
    double energy = 0.0;
};

// The diagnostics pass over one pair list (totals(), element_diagnostics(); not the force path, which is
// force_pass.hpp): per-element virial sums and the potential energy. Serial: it runs at output times only, and a
// serial pass gives one summation order for any thread count. Pairs are sorted by i with CSR offsets (start[i] ..
// start[i+1] are i's pairs). Contacts (CompressionOnly) count while they touch; bonds read their stored damping
// coefficient, contacts compute it from the same formula.
template <bool CompressionOnly, bool Damped, class Law>
void diag_loop(const Law& law, const std::uint32_t* start, const std::uint32_t* Jn, const double* damping,
               double contact_damping_factor, double h, const Box& box, const Particles& p, VirialSums* diag) {
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i) {
        for (std::uint32_t b = start[i]; b < start[i + 1]; ++b) {
            const std::uint32_t j = Jn[b];
            const double dx = p.x[j] - p.x[i];
            const double dy = box.min_image_dy(p.y[j] - p.y[i]);
            double c = 0.0;
            if constexpr (Damped) {
                if constexpr (CompressionOnly) {
                    c = contact_damping_factor * std::sqrt(p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]));
                } else {
                    c = damping[b];
                }
            }
            const auto r = pair_interaction<CompressionOnly, Damped, true>(law, h, dx, dy, p.vx[j] - p.vx[i],
                                                                          p.vy[j] - p.vy[i], p.radius[i] + p.radius[j],
                                                                          0.5 * (p.lambda[i] + p.lambda[j]), c);
            if constexpr (CompressionOnly) {
                if (!r.active) continue;
            }
            // 1/2 F l n n for each element of the pair
            const double wxx = 0.5 * r.f_over_r * dx * dx, wyy = 0.5 * r.f_over_r * dy * dy,
                         wxy = 0.5 * r.f_over_r * dx * dy;
            (*diag->wxx)[i] += wxx;
            (*diag->wxx)[j] += wxx;
            (*diag->wyy)[i] += wyy;
            (*diag->wyy)[j] += wyy;
            (*diag->wxy)[i] += wxy;
            (*diag->wxy)[j] += wxy;
            diag->energy += r.energy;
        }
    }
}

// Mirror wall: element i against its image across x = xw (l = 2 (x_i - xw), l0 = 2 r_i), compression only.
// The image is virtual, so element i takes the whole force, half the pair energy, half the virial and half
// the damping power (the other halves belong to the image).
template <bool Damped, bool Diag, class Law>
void wall_loop(const Law& law, const std::vector<std::uint32_t>& list, double xw, double h, double damping_factor,
               Particles& p, VirialSums* diag) {
    for (const std::uint32_t i : list) {
        const double dx = -2.0 * (p.x[i] - xw);
        const double l0 = 2.0 * p.radius[i];
        const double c = Damped ? damping_factor * std::sqrt(0.5 * p.mass[i]) : 0.0;
        const auto r = pair_interaction<true, Damped, Diag>(law, h, dx, 0.0, -2.0 * p.vx[i], 0.0, l0, p.lambda[i], c);
        if (!r.active || dx >= 0.0) continue;
        if constexpr (Diag) {
            (*diag->wxx)[i] += 0.5 * r.f_over_r * dx * dx;
            diag->energy += 0.5 * r.energy;
        } else {
            p.fx[i] -= r.f_over_r * dx;
            if constexpr (Damped) p.dissipated_power[i] += 0.5 * r.power;
        }
    }
}

// 1 + 2 of a step over elements [lo, hi): half kick with f(t), drift, and (Fused: every step of an advance()
// call after its first) the previous step's closing half kick in front of it. Written as (v + hdt a) + hdt a,
// exactly what separate loops compute, so a run split at any step boundary is bit-identical to an unsplit one.
// The y wrap is two selects (L = 0 when y is not periodic; positions move much less than Ly per step).
// __restrict: the arrays are distinct, which lets the compiler vectorise the loop. Returns the largest |v|^2.
struct KickDrift {
    double hdt, dt, L, ylo, yhi;
};
template <bool Fused>
double kick_drift(const KickDrift& k, std::size_t lo, std::size_t hi, const double* __restrict fx,
                  const double* __restrict fy, const double* __restrict im, double* __restrict vx, double* __restrict vy,
                  double* __restrict x, double* __restrict y) {
    double vmax2 = 0.0;
    for (std::size_t i = lo; i < hi; ++i) {
        const double ax = fx[i] * im[i], ay = fy[i] * im[i];
        double ux = vx[i], uy = vy[i];
        if constexpr (Fused) {
            ux = ux + k.hdt * ax;
            uy = uy + k.hdt * ay;
        }
        ux = ux + k.hdt * ax;
        uy = uy + k.hdt * ay;
        vx[i] = ux;
        vy[i] = uy;
        vmax2 = std::max(vmax2, ux * ux + uy * uy);
        x[i] += k.dt * ux;
        double yy = y[i] + k.dt * uy;
        yy -= yy >= k.yhi ? k.L : 0.0;
        yy += yy < k.ylo ? k.L : 0.0;
        y[i] = yy;
    }
    return vmax2;
}

} // namespace

Simulation::Simulation(Configuration config, const BondLawMaterial& material, const SimulationParams& params)
    : p_(std::move(config.particles)), box_(config.box), bonds_(std::move(config.bonds)), material_(material),
      params_(params), law_(make_bond_law(params.bond_law, material)), diameter_(config.diameter),
      thickness_(config.thickness), density_(config.density) {
    if (p_.size() == 0) throw InputError("simulation: the configuration has no elements");
    if (p_.size() > std::numeric_limits<std::uint32_t>::max() / 2) throw InputError("simulation: too many elements");
    if (!(diameter_ > 0) || !(thickness_ > 0)) throw InputError("simulation: diameter and thickness must be positive");
    if (!(density_ > 0)) density_ = 1.0 / material.parent.V0_m3_kg;
    if (!(params.damping_fraction >= 0.0) || !std::isfinite(params.damping_fraction))
        throw InputError(fmt::format("simulation: damping fraction {} must be >= 0", params.damping_fraction));
    if (!(params.margin_fraction > 0.0 && params.margin_fraction <= 1.0))
        throw InputError(fmt::format("simulation: contact margin fraction {} must lie in (0, 1]", params.margin_fraction));
    if (!(params.skin_fraction > 0.0 && params.skin_fraction <= 1.0))
        throw InputError(fmt::format("simulation: neighbour skin fraction {} must lie in (0, 1]", params.skin_fraction));
    if (!(params.bond_break_strain >= 0.0))
        throw InputError(fmt::format("simulation: bond break strain {} must be >= 0 (0 = off)", params.bond_break_strain));
    if (!(params.thermal_conductivity_W_mK >= 0.0) || !std::isfinite(params.thermal_conductivity_W_mK))
        throw InputError(fmt::format("simulation: thermal conductivity {} W/(m K) must be >= 0 (0 = off)",
                                     params.thermal_conductivity_W_mK));
    conduction_ = FourierConduction::for_lattice(params.thermal_conductivity_W_mK, thickness_);
    if (params.piston.enabled && (!std::isfinite(params.piston.vx) || !std::isfinite(params.piston.vy)))
        throw InputError("simulation: piston velocity must be finite");
    if (!material.product) {
        for (double l : p_.lambda)
            if (l != 0.0) throw InputError("simulation: lambda != 0 but the material has no product phase");
    }
    {
        double rmax = 0.0;
        for (double r : p_.radius) rmax = std::max(rmax, r);
        const double reach = 2.0 * rmax + params.skin_fraction * diameter_;  // interaction reach of a candidate
        if (box_.periodic_y && box_.Ly() < 2.0 * reach)
            throw InputError(fmt::format("simulation: the y period {} m must be at least twice the contact reach "
                                         "(2 r_max + skin = {} m), so no pair interacts through two images",
                                         box_.Ly(), reach));
    }
    c_L_ = lattice_wave_speed(law_, density_);
    if (params.dt > 0.0) {
        dt_ = params.dt;
    } else {
        // Stability limit of the linear lattice: courant = (sqrt3/2) (see simulation.hpp).
        if (!(params.courant > 0.0 && params.courant < 0.5 * std::sqrt(3.0)))
            throw InputError(fmt::format("simulation: Courant number {} must lie in (0, 0.866) (the linear lattice's "
                                         "stability limit is 0.866; default 0.1)",
                                         params.courant));
        dt_ = params.courant * diameter_ / c_L_;
    }
    sort_bonds();
    k0_ = thickness_ * bond_rest_stiffness(law_);
    for (std::size_t b = 0; b < bonds_.size(); ++b) {
        const double mi = p_.mass[bonds_.i[b]], mj = p_.mass[bonds_.j[b]];
        bonds_.damping[b] = params.damping_fraction * 2.0 * std::sqrt(k0_ * mi * mj / (mi + mj));
    }
    if (params.piston.enabled) {
        for (std::size_t i = 0; i < p_.size(); ++i)
            if (p_.body[i] == params.piston.body) {
                p_.vx[i] = params.piston.vx;
                p_.vy[i] = params.piston.vy;
            }
    }
    derive_caches();
    refresh();
}

namespace {
// CSR offsets of a list of pairs sorted by i.
void csr(const std::vector<std::uint32_t>& I, std::size_t n, std::vector<std::uint32_t>& start) {
    start.assign(n + 1, 0);
    for (const std::uint32_t i : I) ++start[i + 1];
    for (std::size_t k = 0; k < n; ++k) start[k + 1] += start[k];
}
} // namespace

void Simulation::derive_caches() {
    const std::size_t n = p_.size();
    inv_mass_.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const bool driven = params_.piston.enabled && p_.body[i] == params_.piston.body;
        inv_mass_[i] = driven ? 0.0 : 1.0 / p_.mass[i];
    }
    csr(bonds_.i, n, bond_start_);
    bond_second_.build(bonds_.j, n);
    uniform_radius_ = 0.0;
    if (model_ == nullptr && n > 0 &&
        std::all_of(p_.radius.begin(), p_.radius.end(), [&](double r) { return r == p_.radius[0]; }))
        uniform_radius_ = p_.radius[0];  // a model may change radii: then always the general path
    csr(contacts_.i, n, contact_start_);
    contact_second_.build(contacts_.j, n);
    mixed_ = material_.product.has_value() &&
             (model_ != nullptr || std::any_of(p_.lambda.begin(), p_.lambda.end(), [](double l) { return l != 0.0; }));
    // Model work is counted from the values the pair energies hold now (after construction, a restore or an
    // external edit followed by refresh()).
    lambda_seen_ = p_.lambda;
    radius_seen_ = p_.radius;
    changed_.assign(n, 0);
}

void Simulation::sort_bonds() {
    // The force loop needs bonds sorted by (i, j) with i < j; a configuration built elsewhere may not be.
    const std::size_t nb = bonds_.size();
    if (bonds_.j.size() != nb || bonds_.ref_dx.size() != nb || bonds_.ref_dy.size() != nb)
        throw InputError("simulation: bond arrays of different lengths");
    bonds_.damping.resize(nb, 0.0);
    std::vector<std::size_t> order(nb);
    for (std::size_t b = 0; b < nb; ++b) {
        if (bonds_.i[b] >= p_.size() || bonds_.j[b] >= p_.size() || bonds_.i[b] == bonds_.j[b])
            throw InputError("simulation: a bond names an element that does not exist, or the same element twice");
        if (bonds_.i[b] > bonds_.j[b]) {
            std::swap(bonds_.i[b], bonds_.j[b]);
            bonds_.ref_dx[b] = -bonds_.ref_dx[b];
            bonds_.ref_dy[b] = -bonds_.ref_dy[b];
        }
        order[b] = b;
    }
    bool in_order = true;
    for (std::size_t b = 1; b < nb && in_order; ++b)
        in_order = bonds_.i[b - 1] < bonds_.i[b] || (bonds_.i[b - 1] == bonds_.i[b] && bonds_.j[b - 1] < bonds_.j[b]);
    if (in_order) return;  // the builders' order already
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return bonds_.i[a] != bonds_.i[b] ? bonds_.i[a] < bonds_.i[b] : bonds_.j[a] < bonds_.j[b];
    });
    BondList sorted;
    for (const std::size_t b : order) {
        sorted.i.push_back(bonds_.i[b]);
        sorted.j.push_back(bonds_.j[b]);
        sorted.damping.push_back(bonds_.damping[b]);
        sorted.ref_dx.push_back(bonds_.ref_dx[b]);
        sorted.ref_dy.push_back(bonds_.ref_dy[b]);
    }
    bonds_ = std::move(sorted);
}

void Simulation::state_restored() {
    const std::size_t n = p_.size();
    for (auto* v : {&p_.y, &p_.vx, &p_.vy, &p_.fx, &p_.fy, &p_.mass, &p_.cell_area, &p_.radius, &p_.radius0, &p_.lambda,
                    &p_.temperature, &p_.pressure, &p_.dissipated_power, &p_.dissipated_energy, &p_.heat_power})
        if (v->size() != n) throw InputError("checkpoint: particle arrays of different lengths");
    if (p_.body.size() != n || p_.grain.size() != n || p_.id.size() != n)
        throw InputError("checkpoint: particle arrays of different lengths");
    const std::size_t nb = bonds_.i.size();
    if (bonds_.j.size() != nb || bonds_.damping.size() != nb || bonds_.ref_dx.size() != nb || bonds_.ref_dy.size() != nb)
        throw InputError("checkpoint: bond arrays of different lengths");
    for (std::size_t b = 0; b < nb; ++b)
        if (bonds_.i[b] >= n || bonds_.j[b] >= n) throw InputError("checkpoint: bond index out of range");
    if (contacts_.i.size() != contacts_.j.size() || contacts_.radius_ref.size() != n || contacts_.x_ref.size() != n ||
        contacts_.y_ref.size() != n || contacts_.reach.size() != n)
        throw InputError("checkpoint: contact arrays inconsistent");
    for (std::size_t c = 0; c < contacts_.i.size(); ++c)
        if (contacts_.i[c] >= n || contacts_.j[c] >= n) throw InputError("checkpoint: contact index out of range");
    for (auto w : contacts_.wall)
        if (w >= n) throw InputError("checkpoint: wall index out of range");
    if (!std::is_sorted(bonds_.i.begin(), bonds_.i.end()) || !std::is_sorted(contacts_.i.begin(), contacts_.i.end()))
        throw InputError("checkpoint: bonds and contacts must be sorted by their first element");
    if (!(dt_ > 0)) throw InputError("checkpoint: dt must be positive");
    derive_caches();
}

void Simulation::refresh() {
    derive_caches();
    rebuild_contacts();
    compute_forces();
    piston_power_prev_ = 0.0;
    if (params_.piston.enabled)
        for (std::size_t i = 0; i < p_.size(); ++i)
            if (p_.body[i] == params_.piston.body)
                piston_power_prev_ -= p_.fx[i] * params_.piston.vx + p_.fy[i] * params_.piston.vy;
}

using detail::SearchBlock;

namespace {
// target = min(target, v) where several blocks (threads) may lower the same entry: the result, the smallest value
// offered, does not depend on the order of the updates. A NaN never lowers.
void lower_shared(double& target, double v) {
    std::atomic_ref<double> a(target);
    double cur = a.load(std::memory_order_relaxed);
    while (v < cur && !a.compare_exchange_weak(cur, v, std::memory_order_relaxed)) {
    }
}

// The inputs of the half search, shared read-only by every block.
struct PairSearch {
    const CellGrid& grid;
    const double* radius;
    // Bonded partners above each element, never candidates: bonds have i < j and are sorted by i, so element i's
    // are partner[partner_start[i] .. partner_start[i + 1]) with the bonds' CSR offsets and second elements.
    const std::uint32_t* partner_start;
    const std::uint32_t* partner;
    double skin;  // a pair closer than this (surface to surface) is a candidate
};

// Candidates i < j for the i of [lo, hi), in search order, and the gaps of the other pairs in range: into gap[]
// for the block's own elements (plain loads and stores, no locked instruction: no other block writes them; i's
// own minimum is kept in a register), into far[] for a j in a later block (shared: the atomic min).
void search_block(const PairSearch& s, std::size_t lo, std::size_t hi, double* gap, double* far, SearchBlock& out) {
    out.per_element.assign(hi - lo, 0);
    out.i.clear();
    out.j.clear();
    out.wall.clear();
    out.i.reserve(4 * (hi - lo));  // a compressed lattice has about three candidates per element
    out.j.reserve(4 * (hi - lo));
    const double* r = s.radius;
    const double skin = s.skin;
    for (std::size_t i = lo; i < hi; ++i) {
        const std::uint32_t* bonded = s.partner + s.partner_start[i];
        const std::uint32_t* bonded_end = s.partner + s.partner_start[i + 1];
        const double ri = r[i];
        double gi = gap[i];  // already lowered by this block's earlier elements
        std::uint32_t found = 0;
        s.grid.for_each_neighbour<true>(i, [&](std::uint32_t j, double dx, double dy) {
            for (const std::uint32_t* b = bonded; b != bonded_end; ++b)  // about three: a plain scan
                if (*b == j) return;
            const double g = std::sqrt(dx * dx + dy * dy) - ri - r[j];
            if (g < skin) {
                out.i.push_back(static_cast<std::uint32_t>(i));
                out.j.push_back(j);
                ++found;
            } else {
                gi = std::min(gi, g);
                if (j < hi) gap[j] = std::min(gap[j], g);
                else lower_shared(far[j], g);
            }
        });
        gap[i] = gi;
        out.per_element[i - lo] = found;
    }
}
} // namespace

double Simulation::contact_search_range() const {
    const double skin = params_.skin_fraction * diameter_;
    const double range = std::max(skin, params_.margin_fraction * diameter_);
    if (!box_.periodic_y) return range;
    // No pair may be in range through two images: 2 (2 r_max + range) <= Ly (>= skin by the constructor check).
    double rmax = 0.0;
    for (double r : p_.radius) rmax = std::max(rmax, r);
    return std::max(skin, std::min(range, 0.5 * box_.Ly() - 2.0 * rmax));
}

void Simulation::rebuild_contacts() {
    const std::size_t n = p_.size();
    const double skin = params_.skin_fraction * diameter_;
    const double range = contact_search_range();
    // The half search (pairs i < j) runs in fixed blocks of i, each block collecting its candidate pairs in search
    // order; the blocks are joined in order, so the list is a serial search's for any thread count. A pair that is
    // no candidate lowers both elements' smallest gap to a non-candidate, non-bonded element: in gap[] (written
    // only by the element's own block) or far[] (from blocks below it), reach = min(gap, far) / 2. Minima are
    // exact in any order, so the reaches do not depend on the thread count either.
    std::vector<double>& gap = contacts_.reach;
    gap.assign(n, range);
    std::vector<double>& far = far_gap_;
    far.assign(n, range);
    const std::size_t nblocks = (n + kBlock - 1) / kBlock;
    const long nbl = static_cast<long>(nblocks);
    const bool par = n >= min_parallel_elements();
    std::vector<SearchBlock>& blocks = search_blocks_;
    blocks.resize(nblocks);
    if (n >= 2) {
        contact_grid_.build(p_, box_, range);
        const PairSearch search{contact_grid_, p_.radius.data(), bond_start_.data(), bonds_.j.data(), skin};
#pragma omp parallel for schedule(static) if (par)
        for (long blk = 0; blk < nbl; ++blk) {
            const std::size_t lo = static_cast<std::size_t>(blk) * kBlock, hi = std::min(n, lo + kBlock);
            search_block(search, lo, hi, gap.data(), far.data(), blocks[static_cast<std::size_t>(blk)]);
        }
    } else {
        for (SearchBlock& s : blocks) {  // no pair: at most one block, of n elements
            s.per_element.assign(n, 0);
            s.i.clear();
            s.j.clear();
            s.wall.clear();
        }
    }
    // Join the blocks in order: where each block's pairs start (serial, one number per block), then per block
    // the pairs, CSR offsets, reaches and reference state (parallel, each block its own ranges).
    std::vector<std::size_t> first_pair(nblocks + 1, 0);
    for (std::size_t b = 0; b < nblocks; ++b) first_pair[b + 1] = first_pair[b] + blocks[b].i.size();
    contacts_.i.resize(first_pair[nblocks]);
    contacts_.j.resize(first_pair[nblocks]);
    contact_start_.resize(n + 1);
    contact_start_[0] = 0;
    contacts_.radius_ref.resize(n);
    contacts_.x_ref.resize(n);
    contacts_.y_ref.resize(n);
#pragma omp parallel for schedule(static) if (par)
    for (long blk = 0; blk < nbl; ++blk) {
        const std::size_t b = static_cast<std::size_t>(blk);
        finish_block(b * kBlock, std::min(n, (b + 1) * kBlock), first_pair[b], skin, far, blocks[b]);
    }
    contacts_.wall.clear();
    contacts_.min_reach = std::numeric_limits<double>::infinity();
    for (const SearchBlock& s : blocks) {
        contacts_.wall.insert(contacts_.wall.end(), s.wall.begin(), s.wall.end());
        contacts_.min_reach = std::min(contacts_.min_reach, s.min_reach);
    }
    contact_second_.build(contacts_.j, n);
    contacts_.shift_x = contacts_.shift_y = 0.0;
    contacts_.slack = contacts_.min_reach;
    contacts_.travel = 0.0;
    ++contacts_.builds;
}

void Simulation::finish_block(std::size_t lo, std::size_t hi, std::size_t first_pair, double skin,
                              const std::vector<double>& far, detail::SearchBlock& s) {
    std::copy(s.i.begin(), s.i.end(), contacts_.i.begin() + static_cast<std::ptrdiff_t>(first_pair));
    std::copy(s.j.begin(), s.j.end(), contacts_.j.begin() + static_cast<std::ptrdiff_t>(first_pair));
    std::size_t at = first_pair;
    for (std::size_t i = lo; i < hi; ++i) {
        at += s.per_element[i - lo];
        contact_start_[i + 1] = static_cast<std::uint32_t>(at);
    }
    // reach: half the smallest gap to a non-candidate; a mirror wall out of the skin limits it too.
    const bool mirror = params_.wall.kind == WallKind::Mirror;
    double least = std::numeric_limits<double>::infinity();
    for (std::size_t i = lo; i < hi; ++i) {
        double reach = 0.5 * std::min(contacts_.reach[i], far[i]);
        if (mirror) {
            const double g = p_.x[i] - params_.wall.x - p_.radius[i];
            if (g < skin) s.wall.push_back(static_cast<std::uint32_t>(i));
            else reach = std::min(reach, g);
        }
        contacts_.reach[i] = reach;
        least = std::min(least, reach);
    }
    s.min_reach = least;
    const auto from = static_cast<std::ptrdiff_t>(lo), to = static_cast<std::ptrdiff_t>(hi);
    std::copy(p_.radius.begin() + from, p_.radius.begin() + to, contacts_.radius_ref.begin() + from);
    std::copy(p_.x.begin() + from, p_.x.begin() + to, contacts_.x_ref.begin() + from);
    std::copy(p_.y.begin() + from, p_.y.begin() + to, contacts_.y_ref.begin() + from);
}

bool Simulation::contacts_stale() {
    if (!std::isfinite(contacts_.travel)) return true;  // forced (a bond broke)
    const std::size_t n = p_.size();
    const long nl = static_cast<long>(n);
    const bool par = n >= min_parallel_elements();
    // Every reduction here is a max / min / or: exact, so the same for any thread count.
    const double* rad = p_.radius.data();
    const double* rr = contacts_.radius_ref.data();
    double growth = 0.0;
    if (model_) {
#pragma omp parallel for schedule(static) reduction(max : growth) if (par)
        for (long i = 0; i < nl; ++i) growth = std::max(growth, rad[i] - rr[i]);
    }
    // Gate: since the last check no element moved more than `travel`, so nothing can have reached its margin
    // while travel + growth stays below the smallest slack left at that check.
    if (contacts_.travel + growth < contacts_.slack) return false;
    const double cx = contacts_.shift_x, cy = contacts_.shift_y;
    // Exact per-element check; also the displacements' bounding box for the next shift.
    const bool grows = model_ != nullptr;
    const double* x = p_.x.data();
    const double* y = p_.y.data();
    const double* xr = contacts_.x_ref.data();
    const double* yr = contacts_.y_ref.data();
    const double* reach = contacts_.reach.data();
    const Box box = box_;
    int stale = 0;
    double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
#pragma omp parallel for schedule(static) reduction(max : hi_x, hi_y, stale) reduction(min : lo_x, lo_y) if (par)
    for (long i = 0; i < nl; ++i) {
        const double Dx = x[i] - xr[i], Dy = box.min_image_dy(y[i] - yr[i]);
        lo_x = std::min(lo_x, Dx);
        hi_x = std::max(hi_x, Dx);
        lo_y = std::min(lo_y, Dy);
        hi_y = std::max(hi_y, Dy);
        const double ex = Dx - cx, ey = Dy - cy;
        const double g = grows ? std::max(0.0, rad[i] - rr[i]) : 0.0;
        stale = std::max(stale, static_cast<int>(std::sqrt(ex * ex + ey * ey) + g >= reach[i]));
    }
    if (stale) return true;
    // Still valid: move the shift to the centre of the displacements and record the slack left with it.
    if (params_.wall.kind != WallKind::Mirror) {
        contacts_.shift_x = 0.5 * (lo_x + hi_x);
        contacts_.shift_y = 0.5 * (lo_y + hi_y);
    }
    const double sx = contacts_.shift_x, sy = contacts_.shift_y;
    double slack = 1e300;
#pragma omp parallel for schedule(static) reduction(min : slack) if (par)
    for (long i = 0; i < nl; ++i) {
        const double ex = x[i] - xr[i] - sx, ey = box.min_image_dy(y[i] - yr[i]) - sy;
        const double g = grows ? std::max(0.0, rad[i] - rr[i]) : 0.0;
        slack = std::min(slack, reach[i] - std::sqrt(ex * ex + ey * ey) - g);
    }
    contacts_.slack = slack;
    contacts_.travel = 0.0;
    return false;
}

void Simulation::compute_forces() {
    const std::size_t n = p_.size(), nb = bonds_.size(), nc = contacts_.size();
    const bool damped = params_.damping_fraction > 0.0;
    const bool heat = conduction_.enabled();
    bond_g_.resize(2 * nb);
    contact_g_.resize(2 * nc);
    bond_pw_.resize(damped ? nb : 0);
    contact_pw_.resize(damped ? nc : 0);
    bond_hq_.resize(heat ? nb : 0);
    contact_hq_.resize(heat ? nc : 0);
    // Contacts and the wall: c = fraction * 2 sqrt(k0 m_ij) = factor * sqrt(m_ij).
    const double cfac = params_.damping_fraction * 2.0 * std::sqrt(k0_);
    const double h = thickness_;
    const detail::PairPassState st{p_.x.data(), p_.y.data(), p_.vx.data(), p_.vy.data(), p_.radius.data(),
                                   p_.lambda.data(), p_.mass.data(), p_.temperature.data(),
                                   box_.periodic_y ? box_.Ly() : 0.0,
                                   box_.periodic_y ? 0.5 * box_.Ly() : std::numeric_limits<double>::infinity(), h};
    const detail::PairSet bset{bond_start_.data(), &bond_second_, {bond_g_.data(), bond_pw_.data(), bond_hq_.data()}, nb};
    const detail::PairSet cset{contact_start_.data(), &contact_second_,
                               {contact_g_.data(), contact_pw_.data(), contact_hq_.data()}, nc};
    const detail::GatherOut gout{p_.fx.data(), p_.fy.data(), p_.dissipated_power.data(), p_.heat_power.data()};
    const double l0_u = 2.0 * uniform_radius_, inv_l0sq_u = uniform_radius_ > 0.0 ? 1.0 / (l0_u * l0_u) : 0.0;
    const double G = conduction_.conductance_W_K;
    const double* lam = p_.lambda.data();
    const bool par = n >= min_parallel_elements();  // below, one thread runs the same passes (same result)
    // Each runtime switch picks a compile-time instantiation of the passes; the law is resolved here, once, into
    // the psi functor the pair pass inlines (the default law's unmixed case is one ForceTable lookup).
    const auto tag = [](bool on, auto&& f) { on ? f(std::true_type{}) : f(std::false_type{}); };
    // table: the unmixed default law's ForceTable when the AVX-512 bond pass may run it (the same bits as the
    // scalar pass, simd_kernels.hpp); nullptr: the scalar pass.
    // mixed: the same law mixing phases by lambda (its tables and its own psi for pairs between the phases).
    const auto run = [&](const auto& psi, auto damped_tag, auto heat_tag, const ForceTable* table,
                         const UniaxialTabulatedBond* mixed = nullptr) {
        constexpr bool D = decltype(damped_tag)::value, H = decltype(heat_tag)::value;
        detail::BondPassArgs simd{nb, bonds_.i.data(), bonds_.j.data(), bonds_.damping.data(), l0_u, inv_l0sq_u,
                                  G, table ? table->view() : ForceTable::View{}, st, bset.r};
        if (mixed) {
            simd.product = mixed->product_force().view();
            simd.mixed_psi = [](const void* law, double q, double lam) {
                return static_cast<const UniaxialTabulatedBond*>(law)->psi(q, lam);
            };
            simd.law = mixed;
        }
#pragma omp parallel if (par)
        {
            if (table) detail::bond_pass_avx512<D, H>(simd);
            else detail::pair_pass<false, D, H>(nb, bonds_.i.data(), bonds_.j.data(), bonds_.damping.data(), cfac,
                                                l0_u, inv_l0sq_u, G, psi, st, bset.r);
            detail::pair_pass<true, D, H>(nc, contacts_.i.data(), contacts_.j.data(), nullptr, cfac, 0.0, 0.0, G, psi,
                                          st, cset.r);
#pragma omp barrier
            detail::gather<D, H>(n, bset, cset, gout);
        }
    };
    std::visit(
        [&](const auto& law) {
            tag(damped, [&](auto damped_tag) {
                tag(heat, [&](auto heat_tag) {
                    using LawT = std::decay_t<decltype(law)>;
                    const auto mixed_psi = [&](double q, std::uint32_t i, std::uint32_t j) {
                        return law.psi(q, 0.5 * (lam[i] + lam[j]));
                    };
                    if constexpr (std::is_same_v<LawT, UniaxialTabulatedBond>) {
                        if (mixed_ && law.has_product() && detail::simd_bond_pass_available()) {
                            run(mixed_psi, damped_tag, heat_tag, &law.parent_force(), &law);
                            return;
                        }
                    }
                    if (mixed_) {
                        run(mixed_psi, damped_tag, heat_tag, nullptr);
                    } else if constexpr (std::is_same_v<LawT, UniaxialTabulatedBond>) {
                        const ForceTable& t = law.parent_force();
                        run([&t](double q, std::uint32_t, std::uint32_t) { return t.psi(q); }, damped_tag, heat_tag,
                            detail::simd_bond_pass_available() ? &t : nullptr);
                    } else {
                        run([&](double q, std::uint32_t, std::uint32_t) { return law.psi(q, 0.0); }, damped_tag, heat_tag,
                            nullptr);
                    }
                });
            });
            if (params_.wall.kind == WallKind::Mirror) {
                // After the gather: one entry per element, so its force adds to the gathered sum in a fixed order.
                if (damped) wall_loop<true, false>(law, contacts_.wall, params_.wall.x, h, cfac, p_, nullptr);
                else wall_loop<false, false>(law, contacts_.wall, params_.wall.x, h, cfac, p_, nullptr);
            }
        },
        law_);
}

void Simulation::break_bonds() {
    const double lim = 1.0 + params_.bond_break_strain;
    std::size_t keep = 0;
    const std::size_t nb = bonds_.size();
    for (std::size_t b = 0; b < nb; ++b) {
        const std::uint32_t i = bonds_.i[b], j = bonds_.j[b];
        const double dx = p_.x[j] - p_.x[i], dy = box_.min_image_dy(p_.y[j] - p_.y[i]);
        const double l0 = p_.radius[i] + p_.radius[j];
        if (dx * dx + dy * dy > lim * lim * l0 * l0) continue;  // broken: dropped, becomes a contact candidate
        bonds_.i[keep] = i;
        bonds_.j[keep] = j;
        bonds_.damping[keep] = bonds_.damping[b];
        bonds_.ref_dx[keep] = bonds_.ref_dx[b];
        bonds_.ref_dy[keep] = bonds_.ref_dy[b];
        ++keep;
    }
    if (keep == nb) return;
    broken_bonds_ += static_cast<std::int64_t>(nb - keep);
    for (auto* v : {&bonds_.damping, &bonds_.ref_dx, &bonds_.ref_dy}) v->resize(keep);
    bonds_.i.resize(keep);
    bonds_.j.resize(keep);
    derive_caches();
    contacts_.travel = std::numeric_limits<double>::infinity();  // rebuild before the next force evaluation
}

namespace {
// Flags of Simulation::changed_ in account_model_work(): the model changed the element's lambda or radius in this
// step; the element is the first of a bond / contact with a changed element (so its pairs are looked at).
constexpr std::uint8_t kChanged = 1, kFirstOfChangedBond = 2, kFirstOfChangedContact = 4;

// The first element in [i, end) whose flags have a bit of `mask` (end if none). Flagged elements are a few per cent
// in a transformation front, so eight flags are tested per load.
std::size_t next_flagged(const std::vector<std::uint8_t>& flags, std::size_t i, std::size_t end, std::uint8_t mask) {
    const std::uint64_t mask8 = 0x0101010101010101ull * mask;
    for (; i + 8 <= end; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, flags.data() + i, sizeof w);
        if (w & mask8) break;
    }
    while (i < end && !(flags[i] & mask)) ++i;
    return i;
}
} // namespace

void Simulation::account_model_work() {
    const std::size_t n = p_.size();
    // Raw pointers: a byte store may alias anything, so through the containers every store would reload them.
    // Branch-free (bitwise or, no short circuit).
    std::uint8_t* flag = changed_.data();
    const double* lam = p_.lambda.data();
    const double* rad = p_.radius.data();
    const double* lam_seen = lambda_seen_.data();
    const double* rad_seen = radius_seen_.data();
    std::uint8_t any = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint8_t c = static_cast<std::uint8_t>((lam[i] != lam_seen[i]) | (rad[i] != rad_seen[i]));
        flag[i] = c;  // kChanged or 0
        any |= c;
    }
    if (!any) return;
    // The pairs with a changed element are those of the flagged first elements: a changed element's own pairs (a
    // contiguous range, pairs are sorted by their first element) and the pairs whose second element changed.
    const auto flag_first_elements = [&](const Incidence& second, const std::vector<std::uint32_t>& first,
                                         std::uint8_t first_flag) {
        const std::uint32_t* start = second.start.data();
        const std::uint32_t* pair = second.pair.data();
        const std::uint32_t* pi = first.data();
        for (std::size_t k = next_flagged(changed_, 0, n, kChanged); k < n; k = next_flagged(changed_, k + 1, n, kChanged)) {
            flag[k] |= first_flag;
            for (std::uint32_t e = start[k]; e < start[k + 1]; ++e) flag[pi[pair[e]]] |= first_flag;
        }
    };
    flag_first_elements(bond_second_, bonds_.i, kFirstOfChangedBond);
    flag_first_elements(contact_second_, contacts_.i, kFirstOfChangedContact);
    // Work of the element model in the discrete scheme, per step (x at t + dt, velocities at t + dt/2):
    //   W = U(x, new radii / lambda) - U(x, old)  +  (dt/2) sum_i v_i . (F_i(new) - F_i(old)).
    // The first term is the pair energy the change creates at fixed positions (sum dU/dr dr + dU/dlambda dlambda);
    // the second is what the closing half kick of this step gives the kinetic energy because it uses the new force
    // instead of the old one. Velocity Verlet conserves K + U to O(dt^2) only for a fixed potential; with this
    // term the ledger K + U + D - W closes to the Verlet error (the term is O(dt) and vanishes as dt -> 0).
    // Over the pairs with a changed element only; energy and force from PairEnergyTable (the law's, no square
    // root, one cache line per lambda node).
    if (model_energy_.empty())
        model_energy_ = PairEnergyTable(law_);
    const double h = thickness_;
    const double* x = p_.x.data();
    const double* y = p_.y.data();
    const double* vx = p_.vx.data();
    const double* vy = p_.vy.data();
    const double hdt = 0.5 * dt_;
    const PairEnergyTable& table = model_energy_;
    double dU = 0.0;
    std::visit(
        [&](const auto& law) {
            // h l0^2 Phi and F / l of one pair at squared length r2, as pair_interaction gives them (a contact out of
            // touch has neither).
            auto energy_force = [&](bool compression_only, double r2, double l0, double lam, double& e, double& f) {
                const double l0sq = l0 * l0;
                if (compression_only && r2 >= l0sq) {
                    e = f = 0.0;
                    return;
                }
                double phi_e = 0.0, psi = 0.0;
                table.evaluate(law, r2 / l0sq, lam, phi_e, psi);
                f = h * psi;
                e = h * l0sq * phi_e;
            };
            auto pair_change = [&](bool compression_only, std::uint32_t i, std::uint32_t j) {
                const double dx = x[j] - x[i], dy = box_.min_image_dy(y[j] - y[i]);
                const double r2 = dx * dx + dy * dy;
                double e1, f1, e0, f0;
                energy_force(compression_only, r2, p_.radius[i] + p_.radius[j], 0.5 * (p_.lambda[i] + p_.lambda[j]), e1, f1);
                energy_force(compression_only, r2, radius_seen_[i] + radius_seen_[j],
                             0.5 * (lambda_seen_[i] + lambda_seen_[j]), e0, f0);
                // force on j = f_over_r (dx, dy), on i the opposite: the kick term is (dt/2) df (d . (v_j - v_i))
                const double dvd = dx * (vx[j] - vx[i]) + dy * (vy[j] - vy[i]);
                return e1 - e0 + hdt * (f1 - f0) * dvd;
            };
            // Fixed chunks of each pair list summed in chunk order: the same bits for any thread count. A chunk's
            // pairs are those of a range of first elements (pairs are sorted by it); only the pairs of flagged first
            // elements are visited (a few per cent of the list in a transformation front), in pair order.
            auto sum_pairs = [&](bool compression_only, const std::vector<std::uint32_t>& pi,
                                 const std::vector<std::uint32_t>& pj, const std::vector<std::uint32_t>& start,
                                 std::uint8_t first_flag) {
                constexpr std::size_t kChunks = 64;
                std::array<double, kChunks> part{};
                const std::size_t np = pi.size(), per = (np + kChunks - 1) / kChunks;
#pragma omp parallel for schedule(static) if (np >= min_parallel_elements())
                for (std::size_t c = 0; c < kChunks; ++c) {
                    double s = 0.0;
                    const std::size_t b_lo = std::min(np, c * per), b_hi = std::min(np, (c + 1) * per);
                    if (b_lo < b_hi) {
                        const std::size_t i_end = std::size_t{pi[b_hi - 1]} + 1;  // the chunk's first elements end
                        for (std::size_t i = next_flagged(changed_, pi[b_lo], i_end, first_flag); i < i_end;
                             i = next_flagged(changed_, i + 1, i_end, first_flag)) {
                            const bool ci = changed_[i] & kChanged;
                            const std::size_t e = std::min<std::size_t>(start[i + 1], b_hi);
                            for (std::size_t b = std::max<std::size_t>(start[i], b_lo); b < e; ++b)
                                if (ci || (changed_[pj[b]] & kChanged)) s += pair_change(compression_only, pi[b], pj[b]);
                        }
                    }
                    part[c] = s;
                }
                double total = 0.0;
                for (const double v : part) total += v;
                return total;
            };
            dU += sum_pairs(false, bonds_.i, bonds_.j, bond_start_, kFirstOfChangedBond);
            dU += sum_pairs(true, contacts_.i, contacts_.j, contact_start_, kFirstOfChangedContact);
            if (params_.wall.kind == WallKind::Mirror) {
                for (const std::uint32_t i : contacts_.wall) {
                    if (!(changed_[i] & kChanged)) continue;
                    const double dx = -2.0 * (x[i] - params_.wall.x);
                    if (!(dx < 0.0)) continue;
                    double e1, f1, e0, f0;
                    energy_force(true, dx * dx, 2.0 * p_.radius[i], p_.lambda[i], e1, f1);
                    energy_force(true, dx * dx, 2.0 * radius_seen_[i], lambda_seen_[i], e0, f0);
                    // the image holds half the energy; element i takes the whole force (fx_i = -f_over_r dx)
                    dU += 0.5 * (e1 - e0) - hdt * (f1 - f0) * dx * vx[i];
                }
            }
        },
        law_);
    model_work_ += dU;
    for (std::size_t i = next_flagged(changed_, 0, n, kChanged); i < n; i = next_flagged(changed_, i + 1, n, kChanged)) {
        lambda_seen_[i] = p_.lambda[i];
        radius_seen_[i] = p_.radius[i];
    }
}

void Simulation::step() { advance(1); }

void Simulation::advance(std::int64_t n_steps) {
    if (n_steps <= 0) return;
    const std::size_t n = p_.size();
    const double dt = dt_, hdt = 0.5 * dt_;
    double* x = p_.x.data();
    double* y = p_.y.data();
    double* vx = p_.vx.data();
    double* vy = p_.vy.data();
    double* fx = p_.fx.data();
    double* fy = p_.fy.data();
    const double* im = inv_mass_.data();
    const bool per = box_.periodic_y;
    const double ylo = box_.y_lo, yhi = box_.y_hi, L = box_.Ly();
    const bool damped = params_.damping_fraction > 0.0;
    const bool piston = params_.piston.enabled;
    const long nl = static_cast<long>(n);
    const bool par = n >= min_parallel_elements();  // below, one thread (same result either way)
    auto piston_power = [&]() {  // power the piston delivers against the current forces: -sum f . v_p
        const std::int32_t pb = params_.piston.body;
        const double pvx = params_.piston.vx, pvy = params_.piston.vy;
        return -block_sum(n, [&](std::size_t i) { return p_.body[i] == pb ? fx[i] * pvx + fy[i] * pvy : 0.0; });
    };
    const bool simd = detail::simd_bond_pass_available();  // the same bits either way (simd_kernels.hpp)
    for (std::int64_t k = 0; k < n_steps; ++k) {
        // 1 + 2: kick and drift (kick_drift), over fixed blocks of elements. The largest speed is a max
        // reduction: exact, so the same for any thread count.
        double vmax2 = 0.0;
        const long nblk = static_cast<long>((n + kBlock - 1) / kBlock);
        const KickDrift kd{hdt, dt, per ? L : 0.0, ylo, yhi};
        const detail::KickDriftArgs kds{hdt, dt, per ? L : 0.0, ylo, yhi, fx, fy, im, vx, vy, x, y};
#pragma omp parallel for schedule(static) reduction(max : vmax2) if (par)
        for (long blk = 0; blk < nblk; ++blk) {
            const std::size_t lo = static_cast<std::size_t>(blk) * kBlock, hi = std::min(n, lo + kBlock);
            double v2;
            if (simd) v2 = k > 0 ? detail::kick_drift_avx512<true>(kds, lo, hi) : detail::kick_drift_avx512<false>(kds, lo, hi);
            else v2 = k > 0 ? kick_drift<true>(kd, lo, hi, fx, fy, im, vx, vy, x, y)
                            : kick_drift<false>(kd, lo, hi, fx, fy, im, vx, vy, x, y);
            vmax2 = std::max(vmax2, v2);
        }
        if (params_.wall.kind == WallKind::Reflecting) {
            const double xw = params_.wall.x;
            const double* r = p_.radius.data();
#pragma omp parallel for schedule(static) if (par)
            for (long il = 0; il < nl; ++il) {
                const std::size_t i = static_cast<std::size_t>(il);
                if (x[i] - r[i] < xw && vx[i] < 0.0) {
                    x[i] = 2.0 * (xw + r[i]) - x[i];
                    vx[i] = -vx[i];
                }
            }
        }
        // A reflection moves an element by up to 2 |v| dt on top of its drift.
        contacts_.travel += (params_.wall.kind == WallKind::Reflecting ? 3.0 : 1.0) * std::sqrt(vmax2) * dt;
        // 3: per-element physics
        if (model_) {
            const StepContext ctx{time_, dt_, step_, box_, bonds_, contacts_};
            model_->advance(ctx, p_);
            account_model_work();
        }
        // 4 + 5: contacts and forces at t + dt (the gather overwrites every force)
        if (contacts_stale()) rebuild_contacts();
        compute_forces();
        if (damped) {
            double* pw = p_.dissipated_power.data();
            double* de = p_.dissipated_energy.data();
#pragma omp parallel for schedule(static) if (par)
            for (long il = 0; il < nl; ++il) de[il] += pw[il] * dt;
            dissipated_total_ += block_sum(n, [&](std::size_t i) { return pw[i] * dt; });
        }
        // The piston's work over the step: trapezoid of its power at t and t + dt.
        if (piston) {
            piston_work_ += hdt * piston_power_prev_;
            piston_power_prev_ = piston_power();
            piston_work_ += hdt * piston_power_prev_;
        }
        if (params_.bond_break_strain > 0.0) break_bonds();
        ++step_;
        time_ += dt_;
    }
    // 6: the closing half kick with f(t + dt) of the last step.
#pragma omp parallel for schedule(static) if (par)
    for (long il = 0; il < nl; ++il) {
        const std::size_t i = static_cast<std::size_t>(il);
        vx[i] = vx[i] + hdt * (fx[i] * im[i]);
        vy[i] = vy[i] + hdt * (fy[i] * im[i]);
    }
}

Totals Simulation::totals() const {
    Totals t;
    for (std::size_t i = 0; i < p_.size(); ++i) {
        const double m = p_.mass[i];
        t.kinetic += 0.5 * m * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
        t.px += m * p_.vx[i];
        t.py += m * p_.vy[i];
        t.mass += m;
    }
    // Potential energy: the diagnostics pass of the pair loop without damping (conservative part only).
    std::vector<double> wxx(p_.size(), 0.0), wyy(p_.size(), 0.0), wxy(p_.size(), 0.0);
    VirialSums vs{&wxx, &wyy, &wxy, 0.0};
    Particles& pm = const_cast<Particles&>(p_);  // the Diag pass writes only into vs
    const double h = thickness_;
    std::visit(
        [&](const auto& law) {
            diag_loop<false, false>(law, bond_start_.data(), bonds_.j.data(), nullptr, 0.0, h, box_, p_, &vs);
            diag_loop<true, false>(law, contact_start_.data(), contacts_.j.data(), nullptr, 0.0, h, box_, p_, &vs);
            if (params_.wall.kind == WallKind::Mirror) wall_loop<false, true>(law, contacts_.wall, params_.wall.x, h, 0.0, pm, &vs);
        },
        law_);
    t.potential = vs.energy;
    t.dissipated = dissipated_total_;
    t.piston_work = piston_work_;
    t.model_work = model_work_;
    return t;
}

ElementDiagnostics Simulation::element_diagnostics() const {
    const std::size_t n = p_.size();
    ElementDiagnostics d;
    d.sxx.assign(n, 0.0);
    d.syy.assign(n, 0.0);
    d.sxy.assign(n, 0.0);
    VirialSums vs{&d.sxx, &d.syy, &d.sxy, 0.0};
    Particles& pm = const_cast<Particles&>(p_);  // the Diag pass writes only into vs
    const double h = thickness_;
    const bool damped = params_.damping_fraction > 0.0;
    const double cfac = params_.damping_fraction * 2.0 * std::sqrt(k0_);
    std::visit(
        [&](const auto& law) {
            auto run = [&](auto damped_tag) {
                constexpr bool D = decltype(damped_tag)::value;
                diag_loop<false, D>(law, bond_start_.data(), bonds_.j.data(), bonds_.damping.data(), cfac, h, box_, p_, &vs);
                diag_loop<true, D>(law, contact_start_.data(), contacts_.j.data(), nullptr, cfac, h, box_, p_, &vs);
                if (params_.wall.kind == WallKind::Mirror)
                    wall_loop<D, true>(law, contacts_.wall, params_.wall.x, h, cfac, pm, &vs);
            };
            if (damped) run(std::true_type{});
            else run(std::false_type{});
        },
        law_);
    compute_volume_ratio(p_, box_, bonds_, d.J);
    d.pressure.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double A = p_.cell_area[i] * d.J[i] * h;
        d.sxx[i] /= A;
        d.syy[i] /= A;
        d.sxy[i] /= A;
        d.pressure[i] = element_pressure(material_, d.J[i], p_.lambda[i]);
    }
    return d;
}

} // namespace shockdem::dem
