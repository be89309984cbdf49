#include "coupling/transition_coupling.hpp"

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "dem/bond_law.hpp"
#include "dem/simd_kernels.hpp"
#include "thermo/mixture.hpp"
#include "thermo/mixture_batch.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace shockdem::coupling {
namespace {

using clock = std::chrono::steady_clock;
double seconds_since(clock::time_point t0) { return std::chrono::duration<double>(clock::now() - t0).count(); }

// dp/dJ of one phase's cold curve at V = J V0_parent: -K(V) / J. Murnaghan: -beta B0 (V0/V)^beta / J, the arithmetic
// of the MurnaghanEos tables this replaced (a Murnaghan material keeps its bits); the other forms K in closed form.
double dpressure_dJ(const thermo::MixturePhase& ph, double V, double J) {
    const thermo::ColdCurve& c = ph.curve;
    if (ph.murnaghan()) return -c.K0_prime * ph.B0_Pa * std::pow(c.V0_m3_kg / V, c.K0_prime) / J;
    return -c.bulk_modulus_at_volume(V) / J;
}

} // namespace

TransitionCoupling::TransitionCoupling(const thermo::TwoPhaseMaterial& material, const TransitionParams& params,
                                       const dem::Particles& particles)
    : material_(material), params_(params), parent_(material.parent.cold()), product_(material.product.cold()),
      parent_phase_(parent_), product_phase_(product_) {
    const std::size_t n = particles.size();
    if (params.tau_s && !(*params.tau_s > 0.0 && std::isfinite(*params.tau_s)))
        throw InputError(fmt::format("transition: relaxation time {} s must be positive", *params.tau_s));
    if (params.restart_every_steps < 0) throw InputError("transition: restart_every_steps must be >= 0");
    // tau = d / v_m (the study's rule, d the element's initial diameter) or a fixed tau for every element: the
    // engine takes diameters, so a fixed tau enters as the diameter tau * v_m.
    std::vector<double> d(n);
    for (std::size_t i = 0; i < n; ++i)
        d[i] = params.tau_s ? *params.tau_s * material.transformation_speed_m_s : 2.0 * particles.radius0[i];
    kinetics::ElementModel model(material, params.order, params.T_initial_K);
    mg_ = model.mie_gruneisen();
    // The pool grows on demand; start with room for a front of a few hundred elements.
    engine_ = std::make_unique<kinetics::KineticsEngine>(std::move(model), d, params.kinetics,
                                                         std::min<std::size_t>(n, 256), 0.0);
    engine_->set_element_ids(particles.id);  // the engine's messages name stable ids
    // p(J) of each pure phase's cold curve (any form), V = J V0_parent, with the exact dp/dJ = -K(V) / J
    // (dpressure_dJ). J in [0.6, 1.25) (p from ~-25 to ~150 GPa for alpha) on 4096 intervals: the cubic Hermite error
    // h^4 max|p^(4)| / 384 is below 0.01 Pa there (Murnaghan p^(4) ~ B0 beta^4 J^(-beta-4) ~ 3e15 Pa at J = 0.6; the
    // Vinet epsilon of materials/iron_modern.toml is of the same order); outside, the cold curve itself. Tested against
    // it for a Murnaghan and a Vinet material (tests/coupling/test_transition_coupling.cpp).
    pure_pressure_ = numerics::HermiteTable<2>(kPressureTableJ[0], kPressureTableJ[1], 4096,
                                               [&](double J, std::array<double, 2>& v, std::array<double, 2>& d) {
                                                   const double V = J * parent_.V0_m3_kg;
                                                   v = {parent_.pressure(V), product_.pressure(V)};
                                                   d = {dpressure_dJ(parent_phase_, V, J), dpressure_dJ(product_phase_, V, J)};
                                               });
    // V(p) of each phase for the mixture Newton (Murnaghan V0 (p/B0 + 1)^(-1/beta) in closed form, Vinet / BM3 by
    // ColdCurve::volume's Brent at the nodes only), dV/dp = -V / K exact (MixturePhase::bulk_modulus). On the kinetics
    // tables' range (-5 to 100 GPa, 4096 intervals) the cubic Hermite error is ~2e-15 relative for Murnaghan (fourth
    // derivative ~2 V / (B0 x)^4), which moves the Newton root by ~3e-4 Pa; Vinet's nodes carry Brent's 1e-15
    // relative on top, the same order (tested). Outside, MixturePhase::volume.
    phase_volumes_ = numerics::HermiteTable<2>(kinetics::ElementModel::kTableMin_Pa, kinetics::ElementModel::kTableMax_Pa,
                                               kinetics::ElementModel::kTableIntervals,
                                               [&](double pr, std::array<double, 2>& v, std::array<double, 2>& d) {
                                                   v = {parent_phase_.volume(pr), product_phase_.volume(pr)};
                                                   d = {-v[0] / parent_phase_.bulk_modulus(pr, v[0]),
                                                        -v[1] / product_phase_.bulk_modulus(pr, v[1])};
                                               });
    // NaN: no cached value (caches, not state: a restored run recomputes the same bits).
    J_last_.assign(n, std::numeric_limits<double>::quiet_NaN());
    p_J_last_.assign(n, 0.0);
    dT_last_.assign(n, std::numeric_limits<double>::quiet_NaN());
    p_start_.assign(n, 0.0);
    p_end_.assign(n, 0.0);
    q_.assign(n, 0.0);
    lambda_start_.assign(n, 0.0);
    dT_pred_.assign(mg_ ? n : 0, 0.0);
    T_pred_.assign(mg_ ? n : 0, 0.0);
    V_pred_.assign(mg_ ? 2 * n : 0, std::numeric_limits<double>::quiet_NaN());
}

double TransitionCoupling::cold_pressure(double J, double lambda, double p_guess) const {
    if ((lambda == 0.0 || lambda == 1.0) && pure_pressure_.contains(J))
        return pure_pressure_.value(J, lambda == 0.0 ? 0 : 1);
    const auto r = mixed_pressure(J * parent_.V0_m3_kg, lambda, p_guess);
    return r.converged ? r.p_Pa : std::numeric_limits<double>::quiet_NaN();
}

thermo::MgElementState TransitionCoupling::mg_state(double J, double lambda, double dT, double p_guess,
                                                    const thermo::MgWarmStart* warm) const {
    const kinetics::ElementModel& m = engine_->model();
    return thermo::mg_element_at_volume(m.mie_gruneisen_parent(), m.mie_gruneisen_product(), J * parent_.V0_m3_kg,
                                        lambda, dT, p_guess, warm);
}

namespace {
// An element at (V, lambda, dT_irr) with no Mie-Grueneisen state (thermo/mie_gruneisen_element.hpp: the Newton and the
// bracketed solve both found none).
constexpr const char* kNoMgState = "no Mie-Grueneisen state at its volume: a phase it holds is past its spinodal there (a "
                                   "hot phase whose thermal pressure exceeds what its cold curve holds in tension, or a "
                                   "mixture stretched beyond every volume it reaches; docs/model.md §2a)";
} // namespace

thermo::MixturePressureResult TransitionCoupling::mixed_pressure(double V_m3_kg, double lambda, double p_start_Pa) const {
    return thermo::mixture_pressure_newton(parent_phase_, product_phase_, V_m3_kg, lambda, p_start_Pa,
                                           thermo::tabulated_volumes(phase_volumes_, parent_phase_, product_phase_));
}

void TransitionCoupling::initialise(dem::Particles& p) const {
    const dem::BondLawMaterial bm{parent_, product_};
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double lam = engine_->initial_lambda();
        p.lambda[i] = lam;
        p.radius[i] = p.radius0[i] * dem::rest_radius_ratio(bm, lam);
        p.pressure[i] = 0.0;
        p.temperature[i] = engine_->model().temperature(0.0, lam, 0.0);
        if (!p.thermal_pressure.empty()) p.thermal_pressure[i] = 0.0;
    }
}

void TransitionCoupling::state_restored(const dem::Particles& p) {
    if (p.lambda.size() != engine_->size())
        throw InputError(fmt::format("checkpoint: particles/lambda has {} entries for {} elements", p.lambda.size(),
                                     engine_->size()));
    engine_->state_restored(p.lambda);
    std::fill(J_last_.begin(), J_last_.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(dT_last_.begin(), dT_last_.end(), std::numeric_limits<double>::quiet_NaN());
    if (p_start_.size() != p.size())
        throw InputError(fmt::format("checkpoint: coupling/p_start has {} entries for {} elements", p_start_.size(),
                                     p.size()));
    for (const double v : p_start_)
        if (!std::isfinite(v)) throw InputError("checkpoint: coupling/p_start holds a non-finite pressure");
}

double TransitionCoupling::transformed_fraction(const dem::Particles& p) const {
    double m = 0.0, ml = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        m += p.mass[i];
        ml += p.mass[i] * p.lambda[i];
    }
    return m > 0.0 ? ml / m : 0.0;
}

void TransitionCoupling::fail(std::size_t i, const dem::Particles& p, double t, double p_Pa, const char* what) const {
    throw SolverError(fmt::format("transition: {} for element id {} at t = {:.6g} ns (J = {:.9g}, p = {:.6g} GPa, "
                                  "T = {:.6g} K, lambda = {:.9g}, branch {})",
                                  what, p.id[i], t * 1e9, J_[i], p_Pa * 1e-9, p.temperature[i], p.lambda[i],
                                  kinetics::branch_name(engine_->branch()[i])));
}

void TransitionCoupling::advance(const dem::StepContext& ctx, dem::Particles& p) {
    if (params_.restart_every_steps > 0 && ctx.step > 0 && ctx.step % params_.restart_every_steps == 0)
        engine_->restart_point();

    // 1: J of every element comes from the force evaluation (dem::StepContext::volume_ratio).
    J_ = ctx.volume_ratio;
    heating_ = ctx.damping_power;

    // 2-5, block by block and in parallel; an exception must not leave the parallel region. Contiguous ranges of
    // blocks per thread measured faster than interleaved blocks (static, 1) for the coupled polycrystal on 2 threads
    // (400 k elements: 10.5 s against 10.8-11.9 s; docs/performance.md), and the gap stayed with the block outputs on
    // cache lines of their own: the contiguous streams, not false sharing. The outputs are summed in block order.
    const auto t0 = clock::now();
    const auto plan = engine_->begin_step(ctx.dt, kinetics::StepInputs{p_start_, p_end_, q_}, p.lambda);
    const std::size_t nb = engine_->block_count();
    block_out_.resize(nb);
#pragma omp parallel for schedule(static) if (nb > 1 && p.size() >= min_parallel_elements())
    for (std::size_t b = 0; b < nb; ++b) {
        BlockOutput& out = block_out_[b];
        out = BlockOutput{};
        try {
            advance_block(b, ctx, plan, p, out);
        } catch (...) {
            out.error = std::current_exception();
        }
    }
    const double wall = seconds_since(t0);
    for (const BlockOutput& out : block_out_)
        if (out.error) std::rethrow_exception(out.error);
    kinetics::KineticsStats stats;
    TransitionLedger d;
    double busy_p = 0.0, busy_k = 0.0, busy_u = 0.0;
    for (const BlockOutput& out : block_out_) {
        stats += out.stats;
        d.transformation_enthalpy_J += out.ledger.transformation_enthalpy_J;
        d.heat_conducted_J += out.ledger.heat_conducted_J;
        d.heat_conducted_net_J += out.ledger.heat_conducted_net_J;
        d.heating_J += out.ledger.heating_J;
        d.thermal_work_J += out.ledger.thermal_work_J;
        busy_p += out.pressure_s;
        busy_k += out.kinetics_s;
        busy_u += out.update_s;
    }
    engine_->end_step(plan, stats);
    ledger_.transformation_enthalpy_J += d.transformation_enthalpy_J;
    ledger_.heat_conducted_J += d.heat_conducted_J;
    ledger_.heat_conducted_net_J += d.heat_conducted_net_J;
    ledger_.heating_J += d.heating_J;
    ledger_.thermal_work_J += d.thermal_work_J;
    const double busy = busy_p + busy_k + busy_u;
    if (busy > 0.0) {
        timings_.pressure_s += wall * busy_p / busy;
        timings_.kinetics_s += wall * busy_k / busy;
        timings_.update_s += wall * busy_u / busy;
    }
    // The next step starts from exactly the pressure the engine was given at this step's end.
    p_start_.swap(p_end_);
}

double TransitionCoupling::converged_or_fail(std::size_t i, const dem::Particles& p, double t, bool converged,
                                             double p_Pa) const {
    if (!converged || !std::isfinite(p_Pa)) fail(i, p, t, p_Pa, "the mixture pressure did not converge");
    return p_Pa;
}

void TransitionCoupling::solve_batch(MixtureBatch& mb) const {
    if (mb.count == 0) return;
    thermo::mixture_pressure_batch(parent_phase_, product_phase_, phase_volumes_.view(), mb.count, mb.V, mb.lambda,
                                   mb.p_start, mb.p_out, mb.status);
    // The lanes whose iterate left the volume table: the scalar solve from the same start (its closed-form volumes).
    for (std::size_t k = 0; k < mb.count; ++k) {
        if (mb.status[k] != thermo::MixtureLane::kScalar) continue;
        const auto r = mixed_pressure(mb.V[k], mb.lambda[k], mb.p_start[k]);
        mb.p_out[k] = r.p_Pa;
        mb.status[k] = r.converged ? thermo::MixtureLane::kConverged : thermo::MixtureLane::kFailed;
    }
}

void TransitionCoupling::advance_block(std::size_t b, const dem::StepContext& ctx,
                                       const kinetics::KineticsEngine::StepPlan& plan, dem::Particles& p,
                                       BlockOutput& out) {
    const auto [lo, hi] = engine_->block_range(b);
    const double t1 = ctx.t + ctx.dt;
    const double V0 = parent_.V0_m3_kg;

    // 2-3: the pressure at the step end with lambda of the step start, the heating power per mass.
    auto t0 = clock::now();
    const auto dT_start = engine_->dT_irr();
    double thermal_work = 0.0;
    // Mixed elements' Newtons eight at a time where the CPU and the phases allow (thermo/mixture_batch.hpp: the same
    // bits as one at a time); the scalar solve takes the rest and every lane the batch hands back.
    const bool batch = !mg_ && dem::detail::simd_bond_pass_available() &&
                       thermo::mixture_batch_available(parent_phase_, product_phase_);
    MixtureBatch mb;
    for (std::size_t i = lo; i < hi; ++i) {
        const double J = J_[i];
        q_[i] = (heating_[i] + p.heat_power[i]) / p.mass[i];
        if (mg_) {
            // The thermal forces' work over the drift (the stepper's, dem::StepContext::thermal_work) comes out of the
            // element's thermal energy (see the top).
            const double w = ctx.thermal_work.empty() ? 0.0 : ctx.thermal_work[i];
            q_[i] -= w / (p.mass[i] * ctx.dt);
            thermal_work += w;
            if (!(J > 0.0) || !std::isfinite(J)) fail(i, p, t1, p.pressure[i], "the element is inverted (J <= 0)");
            const double li = p.lambda[i];
            // The engine's own arithmetic for an element at rest on its branch (kinetics_engine.cpp: dT0 + q (t1 - t0) /
            // c_v), so that step 5 can tell a prediction that came true to the bit.
            const double dT_pred = q_[i] == 0.0 ? dT_start[i]
                                                : dT_start[i] + q_[i] * (plan.t1_s - plan.t0_s) / engine_->model().cv(li);
            // A pure phase's state is a closed form of (J, dT_irr): inputs unchanged to the bit since its last step (a
            // body at rest ahead of the shock) keep it (p_end from the cache, T_pred_ and dT_pred_ as they are).
            const bool pure = li == 0.0 || li == 1.0;
            if (pure && J == J_last_[i] && dT_pred == dT_pred_[i]) {
                p_end_[i] = p_J_last_[i];
                continue;
            }
            // (From the phases' cold volumes at the element's pressure: a warm start from its last state would be state
            // the checkpoint does not hold, and a restart would not continue to the bit.)
            const auto st = mg_state(J, li, dT_pred, p.pressure[i]);
            if (!st.converged || !std::isfinite(st.p_Pa)) fail(i, p, t1, st.p_Pa, kNoMgState);
            p_end_[i] = st.p_Pa;
            dT_pred_[i] = dT_pred;
            T_pred_[i] = st.T_K;
            V_pred_[2 * i] = st.V_parent;
            V_pred_[2 * i + 1] = st.V_product;
            if (pure) {
                J_last_[i] = J;
                p_J_last_[i] = st.p_Pa;
            }
            continue;
        }
        // A pure phase's pressure is a function of J alone (closed form), so an element whose J has not changed by
        // a bit (a body at rest ahead of the shock) keeps it. Mixed elements solve every step: their Newton result
        // depends on the warm start in the last bits.
        const double li = p.lambda[i];
        const bool pure = li == 0.0 || li == 1.0;
        if (J == J_last_[i] && pure) {
            p_end_[i] = p_J_last_[i];
            continue;
        }
        if (!(J > 0.0) || !std::isfinite(J)) fail(i, p, t1, p.pressure[i], "the element is inverted (J <= 0)");
        double pe;
        if (pure && pure_pressure_.contains(J)) {
            pe = pure_pressure_.value(J, li == 0.0 ? 0 : 1);
        } else if (batch && !pure) {
            mb.add(static_cast<std::uint32_t>(i), J * V0, li, p.pressure[i]);
            continue;
        } else {
            const auto r = mixed_pressure(J * V0, li, p.pressure[i]);
            pe = converged_or_fail(i, p, t1, r.converged, r.p_Pa);
        }
        p_end_[i] = pe;
        J_last_[i] = J;
        p_J_last_[i] = pe;
    }
    solve_batch(mb);
    for (std::size_t k = 0; k < mb.count; ++k) {
        const std::size_t i = mb.index[k];
        p_end_[i] = converged_or_fail(i, p, t1, mb.status[k] == thermo::MixtureLane::kConverged, mb.p_out[k]);
        J_last_[i] = J_[i];
        p_J_last_[i] = mb.p_out[k];
    }
    auto t = clock::now();
    out.pressure_s = std::chrono::duration<double>(t - t0).count();

    // 4: kinetics of this block over [t, t + dt]; lambda of the step's start is kept for step 5.
    t0 = t;
    std::copy(p.lambda.begin() + static_cast<std::ptrdiff_t>(lo), p.lambda.begin() + static_cast<std::ptrdiff_t>(hi),
              lambda_start_.begin() + static_cast<std::ptrdiff_t>(lo));
    engine_->advance_block(b, plan, out.stats);
    t = clock::now();
    out.kinetics_s = std::chrono::duration<double>(t - t0).count();

    // 5: radius, pressure and temperature at the new lambda; the ledger.
    t0 = t;
    const dem::BondLawMaterial bm{parent_, product_};
    const auto dT = engine_->dT_irr();
    const auto T_end = engine_->temperature_at_end();
    const kinetics::ElementModel& model = engine_->model();
    double enthalpy = 0.0, conducted = 0.0, conducted_net = 0.0, heating = 0.0;
    // The moved mixed elements' pressures at their new lambda, batched as in step 2 (read in element order below).
    mb.count = 0;
    if (batch)
        for (std::size_t i = lo; i < hi; ++i) {
            const double li = p.lambda[i];
            if (li != lambda_start_[i] && li > 0.0 && li < 1.0)
                mb.add(static_cast<std::uint32_t>(i), J_[i] * V0, li, p_end_[i]);
        }
    solve_batch(mb);
    std::size_t next = 0;  // the next batched element
    for (std::size_t i = lo; i < hi; ++i) {
        double pi = p_end_[i];
        const double li = p.lambda[i];
        const bool moved = li != lambda_start_[i];
        if (moved) {
            // The enthalpy of transformation at the step end's pressure before lambda moved (p_end) and the step's
            // start temperature; with Mie-Grueneisen at the temperature of step 2's state at p_end when that state was
            // a mixture, whose solve gave both phases' volumes there (no solve of their own; T_pred differs from the
            // start's by one step's heating).
            const double dH = mg_ && lambda_start_[i] > 0.0 && lambda_start_[i] < 1.0 && std::isfinite(V_pred_[2 * i]) &&
                                      std::isfinite(V_pred_[2 * i + 1])
                                  ? thermo::mg_enthalpy_at(model.mie_gruneisen_product(), V_pred_[2 * i + 1], T_pred_[i], pi) -
                                        thermo::mg_enthalpy_at(model.mie_gruneisen_parent(), V_pred_[2 * i], T_pred_[i], pi)
                                  : model.enthalpy_of_transformation(pi, p.temperature[i]);
            enthalpy += p.mass[i] * (li - lambda_start_[i]) * dH;
            p.radius[i] = p.radius0[i] * dem::rest_radius_ratio(bm, li);
            J_last_[i] = std::numeric_limits<double>::quiet_NaN();  // its cached pressure was its old lambda's
            if (!mg_ && next < mb.count && mb.index[next] == i) {
                pi = converged_or_fail(i, p, t1, mb.status[next] == thermo::MixtureLane::kConverged, mb.p_out[next]);
                ++next;
            } else if (!mg_) {
                const auto r = mixed_pressure(J_[i] * V0, li, pi);
                pi = converged_or_fail(i, p, t1, r.converged, r.p_Pa);
            }
        }
        if (mg_) {
            // p and T at the step end's (V, lambda, dT_irr); the engine's p_end is its value when lambda did not move
            // and the heating was as predicted (dT_irr = dT_start + q (t1 - t0) / c_v), which keeps CVODE's history.
            // Unchanged inputs (lambda did not move, dT_irr as predicted to the bit): step 2's state is this one.
            if (moved || dT[i] != dT_pred_[i]) {
                // From step 2's state (this step's: the same bits after a restart).
                const thermo::MgWarmStart warm{V_pred_[2 * i], V_pred_[2 * i + 1], T_pred_[i]};
                const auto st = mg_state(J_[i], li, dT[i], pi, &warm);
                if (!st.converged || !std::isfinite(st.p_Pa) || !(st.T_K > 0.0))
                    fail(i, p, t1, st.p_Pa, kNoMgState);
                pi = st.p_Pa;
                p.temperature[i] = st.T_K;
            } else {
                p.temperature[i] = T_pred_[i];
            }
            // A pure phase's thermal pressure in closed form (its cold part is exactly the lattice's curve); a mixture's
            // is its pressure less the cold mixture pressure the lattice's mixed laws are calibrated on.
            if (li == 0.0 || li == 1.0) {
                p.thermal_pressure[i] = thermo::mg_thermal_pressure(
                    li == 0.0 ? model.mie_gruneisen_parent() : model.mie_gruneisen_product(), J_[i] * V0, dT[i]);
            } else {
                const double pc = cold_pressure(J_[i], li, pi - p.thermal_pressure[i]);  // from the last step's cold part
                if (!std::isfinite(pc)) fail(i, p, t1, pi, "the cold mixture pressure behind its thermal pressure did not converge");
                p.thermal_pressure[i] = pi - pc;
            }
        } else if (moved || pi != p.pressure[i] || dT[i] != dT_last_[i]) {
            // T = T_r(p, lambda) + dT_irr is a function of (p, lambda, dT_irr): unchanged inputs keep it; the engine
            // already evaluated it at (p_end, lambda, dT_irr) for the elements it classified at the step end.
            const double T = !moved && !std::isnan(T_end[i]) ? T_end[i] : model.temperature(pi, li, dT[i]);
            if (!std::isfinite(T) || !(T > 0.0)) fail(i, p, t1, pi, "the temperature is not positive and finite");
            p.temperature[i] = T;
            dT_last_[i] = dT[i];
        }
        p.pressure[i] = pi;
        const double hq = p.heat_power[i] * ctx.dt;
        conducted += hq > 0.0 ? hq : 0.0;
        conducted_net += hq;
        // The heat given (damping + conduction); with a thermal pressure q_ also carries the thermal work's debit.
        heating += mg_ ? (heating_[i] + p.heat_power[i]) * ctx.dt : q_[i] * p.mass[i] * ctx.dt;
    }
    out.ledger = {enthalpy, conducted, conducted_net, heating, thermal_work};
    out.update_s = seconds_since(t0);
}

} // namespace shockdem::coupling
