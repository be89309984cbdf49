#pragma once
// The per-element kinetics + temperature engine (issue 3; spec §2-3; design in docs/model.md §4).
//
// Structure-of-arrays state for N elements: lambda, dT_irr, branch. Each mechanical step the caller (the DEM,
// or the single-element driver) gives, per element, p at the start and at the end of the step (p is linear in
// t inside the step) and the heating power per mass q (conduction + viscous dissipation, held over the step);
// advance(dt) moves every element from t to t + dt.
//
// Design for 10^6 elements:
//   * Skip path. An element whose right-hand side is exactly zero over the step — kinetics at rest (frozen, or
//     at the lambda bound its branch drives to) and q == 0 — keeps its state. Its branch cannot change while
//     p stays inside a pressure band [p_lo, p_hi] that depends only on (lambda, dT_irr); the band is solved
//     once (GSL Brent, allocation-free reuse of one solver) when the element comes to rest, so the skip test
//     is five loads and four compares.
//   * Pool of live CVODE solvers for the elements that are not at rest. A solver stays with its element as
//     long as the element keeps being integrated, keeping CVODE's order and step-size history across
//     mechanical steps (CVodeSetStopTime at each step end); it is re-initialised only on activation, branch
//     switch (a root of dG - dG_f, dG - dG_b or the lambda bound), or a pressure jump between steps, and goes
//     back to the pool when the element comes to rest. While q is unchanged CVODE may step past the end of a
//     mechanical step and interpolate there (the right-hand side does not depend on p; roots are checked only
//     up to the step end). Memory: 53 B per element + ~5.5 KB per live solver: each solver's N_Vectors sit in
//     one contiguous arena with a shared ops table (compact_nvector.hpp), and while one element integrates the
//     engine prefetches the solver of the element two ahead, so thousands of live solvers do not turn every
//     CVODE call into cache misses (docs/model.md §4).
//   * All solvers are created in the constructor (pool capacity); the step loop creates none and allocates
//     nothing. Exhausting the pool is an error naming the capacity, not a silent fallback.
// Failure: a CVODE failure on one element throws SolverError with the element's index, time and state
// (lambda, dT_irr, p, T, dG, branch) and the CVODE message; the engine state is then undefined for that step.
#include "kinetics/cvode_element_solver.hpp"
#include "kinetics/element_model.hpp"
#include "kinetics/kinetics_settings.hpp"

#include <cstdint>
#include <gsl/gsl_roots.h>
#include <memory>
#include <span>
#include <vector>

namespace shockdem::kinetics {

// Inputs held over one mechanical step, one entry per element.
struct StepInputs {
    std::span<const double> p_start_Pa;
    std::span<const double> p_end_Pa;
    std::span<const double> heating_W_kg;  // heating power per unit mass (conduction + viscous)
};

// A branch switch or a lambda bound located by root finding, for drivers that log them (optional).
struct BranchEvent {
    std::size_t element = 0;
    double t_s = 0.0, p_Pa = 0.0, lambda = 0.0, dT_irr_K = 0.0;
    Branch from = Branch::Frozen, to = Branch::Frozen;
    bool bound = false;  // lambda reached the bound of its branch (the branch itself is unchanged)
};
class BranchEventSink {
public:
    virtual ~BranchEventSink() = default;
    virtual void on_event(const BranchEvent& e) = 0;
};

// Rest bands never extend below this pressure: above it dG(p, T_r(p, lambda) + dT) increases with p for every
// lambda and dT up to 1500 K (tests/kinetics), so each threshold is crossed once; elements in deeper tension
// take the CVODE path every step.
inline constexpr double kRestBandFloor_Pa = -5.0e9;

class KineticsEngine {
public:
    // diameters_m: each element's diameter d (tau = d / v_m). pool_capacity: live solvers, i.e. the most
    // elements that may be off the skip path in one step (0: one per element).
    KineticsEngine(ElementModel model, std::span<const double> diameters_m, KineticsSettings settings = {},
                   std::size_t pool_capacity = 0, double t_start_s = 0.0);
    ~KineticsEngine();
    KineticsEngine(const KineticsEngine&) = delete;
    KineticsEngine& operator=(const KineticsEngine&) = delete;

    std::size_t size() const { return lambda_.size(); }
    double time() const { return time_; }
    const ElementModel& model() const { return model_; }
    const KineticsSettings& settings() const { return settings_; }

    std::span<const double> lambda() const { return lambda_; }
    std::span<const double> dT_irr() const { return dT_irr_; }
    std::span<const Branch> branch() const { return branch_; }
    double temperature(std::size_t i, double p_Pa) const { return model_.temperature(p_Pa, lambda_[i], dT_irr_[i]); }

    // Overwrite one element's state (restart, tests); its solver history is dropped.
    void set_state(std::size_t i, double lambda, double dT_irr_K);

    // Advance all elements by dt. Returns this call's statistics (also added to totals()).
    KineticsStats advance(double dt_s, const StepInputs& in, BranchEventSink* events = nullptr);

    const KineticsStats& totals() const { return totals_; }
    std::size_t pool_capacity() const { return solvers_.size(); }
    std::size_t live_solvers() const { return solvers_.size() - free_.size(); }
    // Heap bytes of per-element arrays (not counting solvers), for the memory report.
    std::size_t bytes_per_element() const;

private:
    struct Band {
        double lo_Pa, hi_Pa;  // invalid band: lo = +inf, hi = -inf (fails every containment test)
    };
    static constexpr std::int32_t kNoSolver = -1;

    void step_element(std::size_t i, double t0, double t1, double p0, double p1, double q, KineticsStats& st,
                      BranchEventSink* events);
    void integrate(std::size_t i, double t0, double t1, double p0, double p1, double q, bool restart,
                   KineticsStats& st, BranchEventSink* events);
    Band rest_band(Branch b, double lambda, double dT, double p_inside);
    double solve_threshold(double lambda, double dT, double dG_target, double lo, double hi, bool& found);
    void release_solver(std::size_t i);
    [[noreturn]] void fail(std::size_t i, double t, double p, const CvodeElementSolver& s, int flag) const;

    ElementModel model_;
    KineticsSettings settings_;
    double time_;
    double p_search_lo_, p_search_hi_;

    std::vector<double> lambda_, dT_irr_, tau_s_, p_last_end_;
    std::vector<Branch> branch_;
    std::vector<Band> band_;
    std::vector<std::int32_t> solver_of_;

    SundialsContext ctx_;
    std::vector<std::unique_ptr<CvodeElementSolver>> solvers_;
    std::vector<std::int32_t> free_;
    // Each solver's hot byte range, by solver index, in one array: reading it does not touch the solver.
    std::vector<CvodeElementSolver::HotSpan> hot_;
    gsl_root_fsolver* brent_ = nullptr;

    KineticsStats totals_;
};

} // namespace shockdem::kinetics
