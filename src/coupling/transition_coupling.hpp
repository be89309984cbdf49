#pragma once
// The coupled alpha -> epsilon transition in the DEM (study Eqs. 2-12; spec §1-3): the per-element hook of the
// stepper (dem::ElementModel) that joins the mechanics, the two-phase thermodynamics and the CVODE kinetics
// engine. src/dem knows nothing of this; this knows nothing of files or the CLI.
//
// Operator split of one mechanical step t -> t + dt (docs/model.md §7). The stepper calls advance() after the
// drift (positions at t + dt) and before the force evaluation, so everything below acts on this step's forces:
//   1. J_i from the element's bonded neighbours (least-squares deformation gradient, allocation-free),
//      V_i = J_i V0_parent.
//   2. p_i(t + dt) from the mixture EOS at (V_i, lambda_i(t)): closed form for a pure phase, Newton warm-started
//      from the element's previous pressure for a mixed one (thermo/mixture.hpp).
//   3. Heating power per mass q_i = (viscous damping power + conducted heat) / m_i of the last force evaluation
//      (Eq. 7: half of each pair's damping power to each element; Eqs. 5-6: the pair conduction sub-model of the
//      force loop, dem/heat_conduction.hpp), held over the step.
//   4. The kinetics engine advances (lambda, dT_irr) over [t, t + dt] with p linear between p_i(t) (the value
//      given at the previous step) and p_i(t + dt), and T = T_r(p, lambda) + dT_irr driving dG (CVODE with
//      sub-stepping and root finding; frozen-but-heated elements by a closed form; resting ones skipped).
//   5. Radius from lambda (mass constant; dem::rest_radius_ratio), the element's pressure at its new lambda and
//      its temperature T = T_r(p, lambda) + dT_irr. The pair laws follow the pairs' lambda in the force loop.
// The pressure the kinetics sees at the end of a step is computed with lambda of the step's start (first-order
// split; converges with dt): giving the engine the same value as the next step's start keeps CVODE's history.
//
// Threads (OpenMP): steps 2-5 run as one pass over the kinetics engine's element blocks (KineticsEngine::
// kBlockElements consecutive elements): per block the pressures and heating, the engine's step of that block, then
// the update, so a block's data stays in cache between the three, and blocks run on all threads. Each element
// reads and writes only its own entries; the ledger sums, statistics and timings are kept per block and added in
// block order afterwards, so results are bit-identical for any thread count. A failure stops its block and is
// rethrown after the loop, the lowest failing block's first (the same message for any thread count).
//
// Mie-Grueneisen materials (thermal_pressure = "mie-gruneisen", docs/model.md §2a): the element state is (V, lambda,
// dT_irr) with dT_irr the temperature above the isentrope at V (thermo/mie_gruneisen_element.hpp); step 2 gives the
// engine p(V, lambda, dT_irr + q dt / c_v) (the heating over the step is known: q is held), step 5 solves p and T at
// (V, lambda, dT_irr) of the step end, and hands the DEM the element's thermal pressure p_th = p - p_cold(V, lambda)
// (Particles::thermal_pressure; the lattice's pair laws give p_cold). The thermal forces' work over the drift,
// p_th (V(t + dt) - V(t)) per element with p_th of the step start (what the forces of that step used; the stepper's
// dem::StepContext::thermal_work), is taken from the element's thermal energy: q = (heating - work/dt) / m (energy
// equation c_v d dT = q dt - p_th dV).
//
// Restart points: every `restart_every_steps` steps (the checkpoint cadence) every element's CVODE history is
// dropped, in a continuous run as in a restarted one, so a run restored from a checkpoint taken at such a step
// continues bit-identically (the cost in accuracy is measured in docs/model.md §4).
#include "dem/diagnostics.hpp"
#include "dem/element_model.hpp"
#include "kinetics/kinetics_engine.hpp"
#include "numerics/hermite_table.hpp"
#include "thermo/mixture.hpp"
#include "thermo/mixture_batch.hpp"
#include "thermo/two_phase.hpp"

#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace shockdem::coupling {

struct TransitionParams {
    thermo::KineticsOrder order = thermo::KineticsOrder::First;
    double T_initial_K = 300.0;
    kinetics::KineticsSettings kinetics;
    std::optional<double> tau_s;            // fixed relaxation time; empty: tau = d / v_m per element (the study's rule)
    std::int64_t restart_every_steps = 0;   // CVODE restart points (the checkpoint cadence); 0: none
};

// Energy and heat bookkeeping of the coupling (accumulated over the run; part of the checkpoint).
struct TransitionLedger {
    double transformation_enthalpy_J = 0.0;  // sum m (H_product - H_parent)(p, T) dlambda: enthalpy of transformation,
                                             // (p, T) of the step (transition_coupling.cpp, step 5)
    double heat_conducted_J = 0.0;           // heat received by elements through conduction (gross)
    double heat_conducted_net_J = 0.0;       // net heat conducted into all elements (0 to round-off: a check)
    double heating_J = 0.0;                  // sum m q dt: damping + conduction heat given to the kinetics
    double thermal_work_J = 0.0;             // sum p_th dV: work of the thermal pressure on the lattice (Mie-Grueneisen)
};

// Wall-clock seconds spent in each part of advance() (for `bench coupled`). Steps 2-5 run fused and in parallel:
// their wall time is split in proportion to the thread time each part took.
struct TransitionTimings {
    double pressure_s = 0.0;  // J and the mixture pressure
    double kinetics_s = 0.0;  // the kinetics engine
    double update_s = 0.0;    // radius, pressure at the new lambda, temperature
};

class TransitionCoupling : public dem::ElementModel {
public:
    // The J range of the pure-phase pressure tables (outside it the cold curve itself).
    static constexpr double kPressureTableJ[2] = {0.6, 1.25};
    // The pressure the coupling gives a mixed element at J (cold start at 0 Pa), for tests.
    double mixed_phase_pressure(double J, double lambda) const { return mixed_pressure(J * parent_.V0_m3_kg, lambda, 0.0).p_Pa; }
    // The pressure the coupling gives a pure-phase element at J (0: parent, 1: product), for tests.
    double pure_phase_pressure(double J, int phase) const {
        return pure_pressure_.contains(J) ? pure_pressure_.value(J, static_cast<std::size_t>(phase)) : (phase == 0 ? parent_ : product_).pressure(J * parent_.V0_m3_kg);
    }
    // `particles`: the configuration the coupling will drive (its radius0 and mass fix tau and the ids).
    TransitionCoupling(const thermo::TwoPhaseMaterial& material, const TransitionParams& params,
                       const dem::Particles& particles);

    // Puts every element into the initial state (lambda = the kinetics' start value, radius from it, T = T0,
    // p = 0); the caller refreshes the simulation afterwards.
    void initialise(dem::Particles& particles) const;

    bool wants_volume_ratio() const override { return true; }
    bool applies_thermal_pressure() const override { return mg_; }
    void advance(const dem::StepContext& ctx, dem::Particles& particles) override;

    // Per element, the pressure the kinetics engine was given for the end of the last step (at the step's start
    // lambda: the split above; Particles::pressure is the one at the new lambda). Empty before the first step.
    std::span<const double> kinetics_pressure() const { return p_start_; }
    // Mass-weighted mean product fraction.
    double transformed_fraction(const dem::Particles& particles) const;
    const TransitionLedger& ledger() const { return ledger_; }
    const TransitionTimings& timings() const { return timings_; }
    const kinetics::KineticsEngine& engine() const { return *engine_; }
    const TransitionParams& params() const { return params_; }

    // Checkpointing (same visitor as dem::Simulation::visit_state). After reading call state_restored().
    template <class Visitor>
    void visit_state(Visitor&& v) {
        engine_->visit_state(v);
        v("coupling/p_start", p_start_);
        v("coupling/transformation_enthalpy", ledger_.transformation_enthalpy_J);
        v("coupling/heat_conducted", ledger_.heat_conducted_J);
        v("coupling/heat_conducted_net", ledger_.heat_conducted_net_J);
        v("coupling/heating", ledger_.heating_J);
        if (mg_) v("coupling/thermal_work", ledger_.thermal_work_J);
    }
    void state_restored(const dem::Particles& particles);

private:
    [[noreturn]] void fail(std::size_t i, const dem::Particles& particles, double t, double p_Pa,
                           const char* what) const;
    // What one element block contributes to a step (advance()), summed in block order.
    struct BlockOutput {
        TransitionLedger ledger;             // this step's increments
        double pressure_s = 0.0, kinetics_s = 0.0, update_s = 0.0;  // thread time
        kinetics::KineticsStats stats;
        std::exception_ptr error;
    };
    // One block's mixed elements for the batched mixture Newton (thermo/mixture_batch.hpp), in element order.
    struct MixtureBatch {
        static constexpr std::size_t kMax = kinetics::KineticsEngine::kBlockElements;
        std::size_t count = 0;
        std::uint32_t index[kMax];
        double V[kMax], lambda[kMax], p_start[kMax], p_out[kMax];
        thermo::MixtureLane status[kMax];
        void add(std::uint32_t i, double v, double lam, double p0) {
            index[count] = i;
            V[count] = v;
            lambda[count] = lam;
            p_start[count] = p0;
            ++count;
        }
    };
    void solve_batch(MixtureBatch& mb) const;
    // A mixture Newton's result for element i at time t: its pressure, or the run stops naming the element.
    double converged_or_fail(std::size_t i, const dem::Particles& particles, double t, bool converged, double p_Pa) const;
    // Steps 2-5 for the elements of engine block b.
    void advance_block(std::size_t b, const dem::StepContext& ctx, const kinetics::KineticsEngine::StepPlan& plan,
                       dem::Particles& particles, BlockOutput& out);

    // Mie-Grueneisen: the element's pressure and temperature at (J, lambda, dT) (Newton from p_guess for a mixture),
    // and the lattice's cold pressure there (NaN where its mixture Newton does not converge).
    thermo::MgElementState mg_state(double J, double lambda, double dT, double p_guess,
                                    const thermo::MgWarmStart* warm = nullptr) const;
    double cold_pressure(double J, double lambda, double p_guess) const;

    thermo::TwoPhaseMaterial material_;
    TransitionParams params_;
    bool mg_ = false;  // Mie-Grueneisen thermal pressure
    thermo::ColdCurve parent_, product_;                     // the phases' cold curves (any form)
    thermo::MixturePhase parent_phase_, product_phase_;      // the same, prepared for the mixture Newton
    numerics::HermiteTable<2> pure_pressure_;  // p(J) of the pure parent and product (constructor)
    numerics::HermiteTable<2> phase_volumes_;  // V(p) of the parent and product, for the mixture Newton
    thermo::MixturePressureResult mixed_pressure(double V_m3_kg, double lambda, double p_start_Pa) const;
    std::unique_ptr<kinetics::KineticsEngine> engine_;
    // per step, reused (no allocation in advance()); J_ and heating_ view the step's inputs
    std::span<const double> J_, heating_;
    std::vector<double> p_start_, p_end_, q_;
    std::vector<double> lambda_start_;  // lambda at the step's start (the engine advances Particles::lambda in place)
    // Mie-Grueneisen: step 2's predicted dT_irr and the temperature of its state (step 5 reuses the state when lambda
    // did not move and the engine's dT_irr is the prediction to the bit: the same solve with the same inputs).
    std::vector<double> dT_pred_, T_pred_;
    // The phase volumes (parent, product per element) of step 2's state (a pure state's absent phase: 0; NaN before the
    // element's first solve): the enthalpy's volumes and step 5's warm start.
    std::vector<double> V_pred_;
    // Per-element caches of advance() (see there); NaN entries mean "none". Reset on restore.
    std::vector<double> J_last_, p_J_last_, dT_last_;
    std::vector<BlockOutput> block_out_;
    TransitionLedger ledger_;
    TransitionTimings timings_;
};

} // namespace shockdem::coupling
