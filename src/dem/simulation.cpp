#include "dem/simulation.hpp"

#include "core/error.hpp"
#include "dem/block_sum.hpp"
#include "dem/force_pass.hpp"
#include "dem/kick_drift.hpp"
#include "dem/pair_diagnostics.hpp"
#include "dem/simd_kernels.hpp"
#include "dem/threads.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace shockdem::dem {

Simulation::Simulation(Configuration config, const BondLawMaterial& material, const SimulationParams& params,
                       Domain* domain)
    : p_(std::move(config.particles)), box_(config.box), bonds_(std::move(config.bonds)), material_(material),
      params_(params), law_(make_bond_law(params.bond_law, material)), diameter_(config.diameter),
      thickness_(config.thickness), density_(config.density), domain_(domain) {
    if (p_.size() == 0) throw InputError("simulation: the configuration has no elements");
    if (domain_ != nullptr && (params.plastic.enabled || params.piston.enabled))
        throw InputError(fmt::format("simulation: {} on a decomposed simulation is not supported yet (the mechanics only)",
                                     params.plastic.enabled ? "plastic relaxation" : "a piston"));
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
    if (params.plastic.enabled) {
        const PlasticParams& pl = params.plastic;
        if (!(pl.flow_stress >= 0.0) || !std::isfinite(pl.flow_stress))
            throw InputError(fmt::format("simulation: flow stress {} Pa must be >= 0", pl.flow_stress));
        // The explicit update is stable for t_r above ~ dt times the bonds' stiffening (plastic_relaxation.hpp).
        if (!(pl.relaxation_time >= 2.0 * dt_) || !std::isfinite(pl.relaxation_time))
            throw InputError(fmt::format("simulation: plastic relaxation time {:.4g} s must be at least 2 dt = {:.4g} s "
                                         "(the explicit update's stability; 10 dt or more advised)",
                                         pl.relaxation_time, 2.0 * dt_));
        bonds_.plastic_strain.assign(bonds_.size(), 0.0);
        bonds_.rest_factor.assign(bonds_.size(), 1.0);
        plastic_ = PlasticRelaxation(pl, lattice_shear_modulus(law_));
    } else {
        bonds_.plastic_strain.clear();
        bonds_.rest_factor.clear();
    }
    k0_ = thickness_ * bond_rest_stiffness(law_);
    fill_bond_damping();
    if (params.piston.enabled) {
        for (std::size_t i = 0; i < p_.size(); ++i)
            if (p_.body[i] == params.piston.body) {
                p_.vx[i] = params.piston.vx;
                p_.vy[i] = params.piston.vy;
            }
    }
    forces_ = ForceEvaluation(ForceTerms{thickness_, params.damping_fraction, k0_,
                                         FourierConduction::for_lattice(params.thermal_conductivity_W_mK, thickness_)});
    derive_caches();
    refresh();
    if (domain_ != nullptr) fill_model_view();
}


void Simulation::fill_bond_damping() {
    bonds_.damping.resize(bonds_.size());
    for (std::size_t b = 0; b < bonds_.size(); ++b) {
        const double mi = p_.mass[bonds_.i[b]], mj = p_.mass[bonds_.j[b]];
        bonds_.damping[b] = params_.damping_fraction * 2.0 * std::sqrt(k0_ * mi * mj / (mi + mj));
    }
}

void Simulation::set_element_model(ElementModel* m) {
    if (m != nullptr && domain_ != nullptr && m->applies_thermal_pressure())
        throw InputError("simulation: a thermal pressure on a decomposed simulation is not supported yet");
    model_ = m;
    if (domain_ != nullptr) publish_model_fields();
    derive_caches();
}

void Simulation::derive_caches() {
    const std::size_t n = p_.size();
    inv_mass_.assign(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        const bool driven = params_.piston.enabled && p_.body[i] == params_.piston.body;
        inv_mass_[i] = driven ? 0.0 : 1.0 / p_.mass[i];
    }
    bonds_.index.build(bonds_.i, bonds_.j, n);
    uniform_radius_ = 0.0;
    bool any_lambda = std::any_of(p_.lambda.begin(), p_.lambda.end(), [](double l) { return l != 0.0; });
    if (domain_ != nullptr) {
        // The whole model's answer (a process's elements alone could be uniform where the model is not).
        double v[3] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest(), any_lambda ? 1.0 : 0.0};
        for (const double r : p_.radius) {
            v[0] = std::max(v[0], -r);
            v[1] = std::max(v[1], r);
        }
        domain_->max_over_processes(v);
        if (model_ == nullptr && -v[0] == v[1]) uniform_radius_ = v[1];
        any_lambda = v[2] > 0.0;
    } else if (model_ == nullptr && n > 0 &&
               std::all_of(p_.radius.begin(), p_.radius.end(), [&](double r) { return r == p_.radius[0]; })) {
        uniform_radius_ = p_.radius[0];  // a model may change radii: then always the general path
    }
    contacts_.index.build(contacts_.i, contacts_.j, n);
    mixed_ = material_.product.has_value() && (model_ != nullptr || any_lambda);
    // Model work is counted from the values the pair energies hold now (after construction, a restore or an
    // external edit followed by refresh()); without an element model nothing changes them (no ledger kept).
    if (model_) ledger_.reset(p_);
    else ledger_.release();
    thermal_ = model_ != nullptr && model_->applies_thermal_pressure();
    volume_ratio_calc_.keep_element_sums(thermal_);
    thermal_strain_current_ = false;  // positions or bonds may have changed: J is taken again before it is used
}

void Simulation::ensure_thermal_strain() {
    if (thermal_strain_current_) return;
    volume_ratio_calc_.compute(p_, box_, bonds_, volume_ratio_);
    thermal_strain_current_ = true;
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
                    &p_.temperature, &p_.pressure, &p_.thermal_pressure, &p_.dissipated_power, &p_.dissipated_energy, &p_.heat_power})
        if (v->size() != n) throw InputError("checkpoint: particle arrays of different lengths");
    if (p_.body.size() != n || p_.grain.size() != n || p_.id.size() != n)
        throw InputError("checkpoint: particle arrays of different lengths");
    const std::size_t nb = bonds_.i.size();
    if (bonds_.j.size() != nb || bonds_.damping.size() != nb || bonds_.ref_dx.size() != nb || bonds_.ref_dy.size() != nb)
        throw InputError("checkpoint: bond arrays of different lengths");
    const std::size_t npl = params_.plastic.enabled ? nb : 0;
    if (bonds_.plastic_strain.size() != npl || bonds_.rest_factor.size() != npl)
        throw InputError("checkpoint: plastic bond arrays do not match the bonds (or plastic relaxation is off)");
    for (std::size_t b = 0; b < nb; ++b)
        if (bonds_.i[b] >= n || bonds_.j[b] >= n) throw InputError("checkpoint: bond index out of range");
    if (contacts_.i.size() != contacts_.j.size() || contacts_.radius_ref.size() != n || contacts_.x_ref.size() != n ||
        contacts_.y_ref.size() != n || contacts_.reach.size() != n)
        throw InputError("checkpoint: contact arrays inconsistent");
    for (std::size_t c = 0; c < contacts_.i.size(); ++c)
        if (contacts_.i[c] >= n || contacts_.j[c] >= n) throw InputError("checkpoint: contact index out of range");
    if (contacts_.near_i.size() != contacts_.near_j.size()) throw InputError("checkpoint: contact arrays inconsistent");
    for (std::size_t c = 0; c < contacts_.near_i.size(); ++c)
        if (contacts_.near_i[c] >= n || contacts_.near_j[c] >= n)
            throw InputError("checkpoint: near-pair index out of range");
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
    piston_power_prev_ = piston_power();
}

ContactSearchParams Simulation::search_params(bool with_range) const {
    // The range (a pass over the radii) only for a rebuild; the staleness test needs the skin and the wall.
    const double skin = params_.skin_fraction * diameter_;
    ContactSearchParams sp{skin, 0.0, params_.wall, domain_, {}};
    if (with_range) {
        if (domain_ != nullptr) {
            sp.frame = domain_frame();
            sp.range = ContactSearch::range_for(sp.frame.r_max, box_, skin, params_.margin_fraction * diameter_);
        } else {
            sp.range = ContactSearch::range_for(p_, box_, skin, params_.margin_fraction * diameter_);
        }
    }
    return sp;
}

void Simulation::rebuild_contacts() {
    remove_dead_bonds();  // the search tells bonded pairs from the bond list: a broken pair must not be one
    // A decomposed simulation: the ghosts the owned elements need now (every element within reach of a candidate or
    // near pair of an owned one: 2 r_max + range between centres) and the bonds of the owned elements on the new slots.
    const ContactSearchParams sp = search_params(true);
    if (domain_ != nullptr) take_ghosts(sp);
    search_.rebuild(p_, box_, bonds_, bonds_.index.start, sp, contacts_);
}

void Simulation::take_ghosts(const ContactSearchParams& sp) {
    if (!domain_->rehalo(p_, bonds_, 2.0 * sp.frame.r_max + sp.range)) return;  // the ghost layer still serves
    fill_bond_damping();
    owned_slots_.clear();
    const auto& own = domain_->owned();
    for (std::size_t s = 0; s < own.size(); ++s)
        if (own[s]) owned_slots_.push_back(static_cast<std::uint32_t>(s));
    volume_ratio_calc_ = VolumeRatioCalculator{};  // its shapes were of the old slots
    derive_caches();
}

ForceScene Simulation::force_scene() const {
    return {box_, bonds_, contacts_, params_.wall, mixed_, uniform_radius_};
}

void Simulation::compute_forces() {
    forces_.compute(law_, force_scene(), p_);
    if (thermal_) {  // on top of every pair force (the J sums of these positions: after a drift, step 3's)
        ensure_thermal_strain();
        thermal_forces_.add_forces(volume_ratio_calc_, thickness_, box_, bonds_, p_);
    }
}

double Simulation::piston_power() const {
    // The power the piston delivers against the current forces: -sum f . v_p.
    if (!params_.piston.enabled) return 0.0;
    const std::int32_t pb = params_.piston.body;
    const double pvx = params_.piston.vx, pvy = params_.piston.vy;
    const double* fx = p_.fx.data();
    const double* fy = p_.fy.data();
    return -block_sum(p_.size(), [&](std::size_t i) { return p_.body[i] == pb ? fx[i] * pvx + fy[i] * pvy : 0.0; });
}

namespace {
// The first and the second element of each of the listed bonds.
std::pair<std::vector<std::uint32_t>, std::vector<std::uint32_t>> pair_elements(const BondList& bonds,
                                                                             const std::vector<std::uint32_t>& list) {
    std::vector<std::uint32_t> bi(list.size()), bj(list.size());
    for (std::size_t k = 0; k < list.size(); ++k) {
        bi[k] = bonds.i[list[k]];
        bj[k] = bonds.j[list[k]];
    }
    return {std::move(bi), std::move(bj)};
}
} // namespace

void Simulation::break_bonds() {
    const double lim2 = (1.0 + params_.bond_break_strain) * (1.0 + params_.bond_break_strain);
    const std::size_t nb = bonds_.size();
    const auto broken = [&](std::size_t b) {
        const std::uint32_t i = bonds_.i[b], j = bonds_.j[b];
        const double dx = p_.x[j] - p_.x[i], dy = box_.min_image_dy(p_.y[j] - p_.y[i]);
        const double l0 = bonds_.plastic() ? (p_.radius[i] + p_.radius[j]) * bonds_.rest_factor[b] : p_.radius[i] + p_.radius[j];
        return dx * dx + dy * dy > lim2 * l0 * l0;
    };
    // Most steps break nothing. The force pass's largest q = (l / l0)^2 per chunk of bonds says so without a pass (its
    // q and the test's l^2 > lim^2 l0^2 round differently: the gate keeps a margin of 1e-12), and where: only the
    // chunks past the gate are tested, bond by bond in increasing index (a polycrystal impact breaks bonds in most
    // steps, a few at a time; a scan of every bond was most of a breaking step's cost). A dead bond (broken in an
    // earlier step, not yet removed) is past the gate still: it is not broken again.
    const double gate = lim2 * (1.0 - 1.0e-12);
    const std::vector<double>& chunk_q = forces_.bond_chunk_max_q();
    std::vector<std::uint32_t>& gone = broken_scratch_;  // the bonds broken now, increasing
    gone.clear();
    for (std::size_t c = 0; c < chunk_q.size(); ++c) {
        if (!(chunk_q[c] > gate)) continue;
        for (std::size_t b = c * detail::kQChunk, e = std::min(nb, b + detail::kQChunk); b < e; ++b)
            if (broken(b) && !bonds_.is_dead(static_cast<std::uint32_t>(b))) gone.push_back(static_cast<std::uint32_t>(b));
    }
    if (gone.empty()) return;
    if (domain_ == nullptr) {
        broken_bonds_ += static_cast<std::int64_t>(gone.size());
    } else {  // each bond on one process: its first end's (both holding processes break it)
        const auto& own = domain_->owned();
        for (const std::uint32_t b : gone) broken_bonds_ += own[bonds_.i[b]];
    }
    const auto [bi, bj] = pair_elements(bonds_, gone);  // the broken pairs: they become contact candidates
    if (domain_ != nullptr) domain_->bonds_broken(bi, bj);
    // Dead from now on (pairs.hpp, BondList::dead): J's reference shapes of their elements without them (strain.hpp).
    const std::size_t n_dead = bonds_.dead.size();
    bonds_.dead.insert(bonds_.dead.end(), gone.begin(), gone.end());
    std::inplace_merge(bonds_.dead.begin(), bonds_.dead.begin() + static_cast<std::ptrdiff_t>(n_dead), bonds_.dead.end());
    std::vector<std::uint32_t> ends(bi);
    ends.insert(ends.end(), bj.begin(), bj.end());
    volume_ratio_calc_.bonds_removed(bonds_, ends);
    // A candidate needs no reach, so the list stays valid with the broken pairs in it (contact_search.hpp).
    const std::size_t n = p_.size();
    ContactSearch::add_pairs(bi, bj, contacts_);
    contacts_.index.build(contacts_.i, contacts_.j, n);
    // The passes of plastic relaxation and the thermal forces iterate the bonds themselves: for them, removed now.
    if (bonds_.plastic() || thermal_) remove_dead_bonds();
    // The next step's thermal work starts from J of these positions with these bonds (what a restart recomputes):
    // the change of J a break makes at fixed positions is no work of the thermal forces.
    if (thermal_) volume_ratio_calc_.compute(p_, box_, bonds_, volume_ratio_);
}

void Simulation::remove_dead_bonds() {
    std::vector<std::uint32_t>& gone = bonds_.dead;
    if (gone.empty()) return;
    const auto [bi, bj] = pair_elements(bonds_, gone);
    // Compact every per-bond array, the order kept.
    erase_positions(bonds_.i, gone);
    erase_positions(bonds_.j, gone);
    erase_positions(bonds_.damping, gone);
    erase_positions(bonds_.ref_dx, gone);
    erase_positions(bonds_.ref_dy, gone);
    if (bonds_.plastic()) {
        erase_positions(bonds_.plastic_strain, gone);
        erase_positions(bonds_.rest_factor, gone);
    }
    // The index follows the removal in streaming passes (one per removed bond); many at once: rebuilt.
    if (gone.size() <= kBreaksIndexedInPlace) bonds_.index.remove_pairs(gone, bi, bj);
    else bonds_.index.build(bonds_.i, bonds_.j, p_.size());
    gone.clear();
    // J's shapes left the dead bonds out when they broke: the same values now, of the compacted list (no element taken
    // again, only the list's new size).
    volume_ratio_calc_.bonds_removed(bonds_, {});
}

void Simulation::step() { advance(1); }

void Simulation::advance(std::int64_t n_steps) { advance_steps(n_steps, nullptr); }

void Simulation::advance_prescribed(std::int64_t n_steps, const UniaxialStrainRamp& ramp) {
    if (domain_ != nullptr) throw InputError("simulation: a prescribed motion on a decomposed simulation is not supported yet");
    if (!(ramp.strain_rate_per_s > 0.0) || !std::isfinite(ramp.strain_rate_per_s))
        throw InputError(fmt::format("strain rate: must be a positive finite number of 1/s (got {})", ramp.strain_rate_per_s));
    advance_steps(n_steps, &ramp);
}

void Simulation::advance_steps(std::int64_t n_steps, const UniaxialStrainRamp* ramp) {
    if (n_steps <= 0) return;
    const double dt = dt_, hdt = 0.5 * dt_;
    const bool per = box_.periodic_y;
    const double ylo = box_.y_lo, yhi = box_.y_hi, L = box_.Ly();
    const bool damped = params_.damping_fraction > 0.0;
    const bool piston = params_.piston.enabled;
    // The arrays (a decomposed simulation's change at each contact rebuild: the ghosts follow the positions).
    std::size_t n = 0;
    long nl = 0;
    bool par = false;
    double *x = nullptr, *y = nullptr, *vx = nullptr, *vy = nullptr, *fx = nullptr, *fy = nullptr;
    const double* im = nullptr;
    const auto bind = [&] {
        n = p_.size();
        nl = static_cast<long>(n);
        par = n >= min_parallel_elements();  // below, one thread (same result either way)
        x = p_.x.data();
        y = p_.y.data();
        vx = p_.vx.data();
        vy = p_.vy.data();
        fx = p_.fx.data();
        fy = p_.fy.data();
        im = inv_mass_.data();
    };
    bind();
    const bool simd = detail::simd_bond_pass_available();  // the same bits either way (simd_kernels.hpp)
    const bool thermal = thermal_;
    const bool wants_J = model_ && (model_->wants_volume_ratio() || thermal);
    const bool plastic = params_.plastic.enabled;
    if (thermal) ensure_thermal_strain();  // J at t, the start of the first step's drift
    for (std::int64_t k = 0; k < n_steps; ++k) {
        // 1 + 2: kick and drift, over fixed blocks of elements. The largest speed is a max reduction: exact, so the
        // same for any thread count.
        double vmax2 = 0.0;
        const long nblk = static_cast<long>((n + kBlock - 1) / kBlock);
        const detail::KickDriftArgs kds{hdt, dt, per ? L : 0.0, ylo, yhi, fx, fy, im, vx, vy, x, y};
        if (ramp) {
            // The prescribed motion over [t, t + dt]: x scaled about x_ref by a(t + dt) / a(t), the velocity of the
            // affine field at t + dt (what the damping of this step's forces sees).
            const double a0 = 1.0 - ramp->strain_rate_per_s * (time_ - ramp->t_start_s);
            const double a1 = a0 - ramp->strain_rate_per_s * dt;
            if (!(a1 > 0.0)) throw SolverError(fmt::format("strain ramp: V/V0 = {:.4g} at t = {:.6g} s, nothing left to compress", a1, time_ + dt));
            const double scale = a1 / a0, rate = -ramp->strain_rate_per_s / a1, xr = ramp->x_ref_m;
#pragma omp parallel for schedule(static) reduction(max : vmax2) if (par)
            for (long il = 0; il < nl; ++il) {
                const std::size_t i = static_cast<std::size_t>(il);
                x[i] = xr + (x[i] - xr) * scale;
                vx[i] = (x[i] - xr) * rate;
                vy[i] = 0.0;
                vmax2 = std::max(vmax2, vx[i] * vx[i]);
            }
        } else {
#pragma omp parallel for schedule(static) reduction(max : vmax2) if (par)
            for (long blk = 0; blk < nblk; ++blk) {
                const std::size_t lo = static_cast<std::size_t>(blk) * kBlock, hi = std::min(n, lo + kBlock);
                double v2;
                if (simd) v2 = k > 0 ? detail::kick_drift_avx512<true>(kds, lo, hi) : detail::kick_drift_avx512<false>(kds, lo, hi);
                else v2 = k > 0 ? detail::kick_drift<true>(kds, lo, hi) : detail::kick_drift<false>(kds, lo, hi);
                vmax2 = std::max(vmax2, v2);
            }
        }
        if (!ramp && params_.wall.kind == WallKind::Reflecting) {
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
        if (domain_ != nullptr) {
            // The ghosts' kicks lacked their pairs beyond the ghost layer: their owners' positions and half-step
            // velocities replace them, and the largest speed is the whole model's (the same max as one process's: a
            // reflection keeps |v|).
            domain_->update_ghost_kinematics(p_);
            vmax2 = 0.0;
#pragma omp parallel for schedule(static) reduction(max : vmax2) if (par)
            for (long il = 0; il < nl; ++il) vmax2 = std::max(vmax2, vx[il] * vx[il] + vy[il] * vy[il]);
            vmax2 = domain_->max_over_processes(vmax2);
        }
        // A reflection moves an element by up to 2 |v| dt on top of its drift.
        contacts_.travel += (params_.wall.kind == WallKind::Reflecting ? 3.0 : 1.0) * std::sqrt(vmax2) * dt;
        // 3: per-element physics: J from the bonds at t + dt when the model asks for it, the heating of the force
        // evaluation at t; the pair-energy change of what it changed is the model's work.
        if (model_) {
            if (thermal) {
                // J at t (current: ensured above, kept below); J at t - dt (state; the first step takes J at t).
                if (volume_ratio_previous_.size() != n) volume_ratio_previous_ = volume_ratio_;
                volume_ratio_start_.swap(volume_ratio_);
            }
            if (wants_J) volume_ratio_calc_.compute(p_, box_, bonds_, volume_ratio_);
            // The thermal forces' work, p_th(t) (V(t + dt) - V(t - dt)) / 2 with the p_th of the forces at t (before
            // advance() sets the new one): second order (thermal_pressure_forces.hpp).
            if (thermal) {
                thermal_work_ += thermal_pressure_work(p_, thickness_, volume_ratio_previous_, volume_ratio_, thermal_work_element_);
                volume_ratio_previous_.swap(volume_ratio_start_);  // J at t for the next step
            }
            if (domain_ != nullptr) {
                advance_owned_model(wants_J);
            } else {
                model_->advance({time_, dt_, step_, box_, bonds_, contacts_,
                                 wants_J ? std::span<const double>(volume_ratio_) : std::span<const double>(),
                                 p_.dissipated_power,
                                 thermal ? std::span<const double>(thermal_work_element_) : std::span<const double>()},
                                p_);
            }
            model_work_ += ledger_.account(law_, thickness_, dt_, p_, box_, bonds_, contacts_, params_.wall,
                                           domain_ != nullptr ? domain_->owned().data() : nullptr);
        }
        // 4 + 5: contacts and forces at t + dt (the gather overwrites every force)
        if (search_.stale(p_, box_, search_params(false), model_ != nullptr, contacts_)) {
            rebuild_contacts();
            bind();
        }
        if (plastic) {  // 4b: at these positions (J computed again only where the model did not ask for it)
            if (!wants_J) volume_ratio_calc_.compute(p_, box_, bonds_, volume_ratio_);  // (a thermal model: wants_J)
            model_work_ += plastic_.apply(law_, material_, mixed_, thickness_, dt_, p_, box_, bonds_, contacts_,
                                          volume_ratio_, plastic_heat_);
        }
        compute_forces();
        if (plastic) {
            if (!ramp) model_work_ += plastic_.kick_work(p_, box_, bonds_, inv_mass_, dt_);
            // the released energy as this step's heating power, on the damping's path (below, and the coupling's)
            double* pw = p_.dissipated_power.data();
            const double* q = plastic_heat_.data();
            const double inv_dt = 1.0 / dt;
#pragma omp parallel for schedule(static) if (par)
            for (long il = 0; il < nl; ++il) {
                const std::size_t i = static_cast<std::size_t>(il);
                pw[i] = (damped ? pw[i] : 0.0) + q[i] * inv_dt;
            }
        }
        if (damped || plastic) {
            // The step's damping work: per element and in total, one pass (the total over the fixed blocks of
            // block_sum.hpp, each in index order, added in block order: the same for any thread count).
            double* pw = p_.dissipated_power.data();
            double* de = p_.dissipated_energy.data();
            const long nblk = static_cast<long>((n + kBlock - 1) / kBlock);  // (n of this step's rebuild)
            dissipation_part_.resize(static_cast<std::size_t>(nblk));
            double* part = dissipation_part_.data();
            const std::uint8_t* own = domain_ != nullptr ? domain_->owned().data() : nullptr;  // the total: owned only
#pragma omp parallel for schedule(static) if (par)
            for (long blk = 0; blk < nblk; ++blk) {
                const std::size_t lo = static_cast<std::size_t>(blk) * kBlock, hi = std::min(n, lo + kBlock);
                double s = 0.0;
                for (std::size_t i = lo; i < hi; ++i) {
                    const double w = pw[i] * dt;
                    de[i] += w;
                    if (own == nullptr || own[i]) s += w;
                }
                part[blk] = s;
            }
            double total = 0.0;
            for (long blk = 0; blk < nblk; ++blk) total += part[blk];
            dissipated_total_ += total;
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
    // 6: the closing half kick with f(t + dt) of the last step (a prescribed motion has none).
    if (ramp) return;
#pragma omp parallel for schedule(static) if (par)
    for (long il = 0; il < nl; ++il) {
        const std::size_t i = static_cast<std::size_t>(il);
        vx[i] = vx[i] + hdt * (fx[i] * im[i]);
        vy[i] = vy[i] + hdt * (fy[i] * im[i]);
    }
    // The ghosts' closing kick lacked their pairs beyond the ghost layer: their owners' velocities at t, for what reads
    // the state between steps (the diagnostics' damping term).
    if (domain_ != nullptr) domain_->update_ghost_kinematics(p_);
}

std::vector<Simulation::MemoryPart> Simulation::memory_use() const {
    return {{"particles (20 arrays)", p_.memory_bytes()},
            {"bonds and their index", bonds_.memory_bytes()},
            {"contact candidates and their index", contacts_.memory_bytes()},
            {"contact search (cell grid, blocks)", search_.memory_bytes()},
            {"force pass (per-pair results)", forces_.memory_bytes()},
            {"J (strain products, shapes)", volume_ratio_calc_.memory_bytes() + heap_bytes(volume_ratio_)},
            {"model-work ledger", ledger_.memory_bytes()},
            {"plastic relaxation", plastic_.memory_bytes() + heap_bytes(plastic_heat_)},
            {"thermal-pressure forces", thermal_forces_.memory_bytes() +
                                            heap_bytes(volume_ratio_start_, thermal_work_element_, volume_ratio_previous_)},
            {"stepper (inverse masses, block sums)", heap_bytes(inv_mass_, dissipation_part_)}};
}

Totals Simulation::totals() const {
    if (domain_ != nullptr) {
        // Over the owned elements and, for the pairs, half per owned end; summed over processes (diagnostics: the
        // rounding of the sums depends on the process count). The accumulated damping and model work are this
        // process's shares (the owned elements' damping work, the ledger's half a pair per owned end).
        const std::uint8_t* own = domain_->owned().data();
        double v[7] = {0, 0, 0, 0, dissipated_total_, 0, model_work_};
        for (std::size_t i = 0; i < p_.size(); ++i) {
            if (!own[i]) continue;
            const double m = p_.mass[i];
            v[0] += 0.5 * m * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
            v[1] += m * p_.vx[i];
            v[2] += m * p_.vy[i];
            v[3] += m;
        }
        PairScene scene{box_, bonds_, contacts_, params_.wall};
        scene.owned = own;
        v[5] = pair_potential_energy(law_, thickness_, p_, scene);
        domain_->sum_over_processes(v);
        Totals t;
        t.kinetic = v[0];
        t.px = v[1];
        t.py = v[2];
        t.mass = v[3];
        t.dissipated = v[4];
        t.potential = v[5];
        t.model_work = v[6];
        return t;
    }
    Totals t;
    for (std::size_t i = 0; i < p_.size(); ++i) {
        const double m = p_.mass[i];
        t.kinetic += 0.5 * m * (p_.vx[i] * p_.vx[i] + p_.vy[i] * p_.vy[i]);
        t.px += m * p_.vx[i];
        t.py += m * p_.vy[i];
        t.mass += m;
    }
    // Potential energy: the pair sums without damping (conservative part only).
    t.potential = pair_potential_energy(law_, thickness_, p_, {box_, bonds_, contacts_, params_.wall});
    t.dissipated = dissipated_total_;
    t.piston_work = piston_work_;
    t.model_work = model_work_;
    // The thermal work booked so far (p(t_n) (V(t_n+1) - V(t_n-1)) / 2 per step) plus the half still in flight: the
    // last drift's second half, p(now) (V(now) - V(now - dt)) / 2, which the next step books. Verlet's kinetic energy
    // holds it already (the closing half kick used the forces of p(now)).
    t.thermal_work = thermal_work_;
    if (thermal_ && volume_ratio_previous_.size() == p_.size() && volume_ratio_.size() == p_.size())
        for (std::size_t i = 0; i < p_.size(); ++i)
            t.thermal_work += 0.5 * p_.thermal_pressure[i] * p_.cell_area[i] * thickness_ * (volume_ratio_[i] - volume_ratio_previous_[i]);
    return t;
}

ElementDiagnostics Simulation::element_diagnostics() const {
    const std::size_t n = p_.size();
    ElementDiagnostics d;
    pair_virial_sums(law_, forces_.terms(), p_, {box_, bonds_, contacts_, params_.wall}, d.sxx, d.syy, d.sxy);
    VolumeRatioCalculator strain;  // J (and, with a thermal pressure, its sums) of these positions
    strain.keep_element_sums(thermal_);
    strain.compute(p_, box_, bonds_, d.J);
    if (thermal_) ThermalPressureForces{}.add_virial(strain, thickness_, box_, bonds_, p_, d.sxx, d.syy, d.sxy);
    d.pressure.resize(n);
    const double h = thickness_;
    for (std::size_t i = 0; i < n; ++i) {
        const double A = p_.cell_area[i] * d.J[i] * h;
        d.sxx[i] /= A;
        d.syy[i] /= A;
        d.sxy[i] /= A;
        d.pressure[i] = element_pressure(material_, d.J[i], p_.lambda[i]) + (thermal_ ? p_.thermal_pressure[i] : 0.0);
    }
    return d;
}

} // namespace shockdem::dem
