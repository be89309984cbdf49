#pragma once
// Integrator settings and run statistics of the kinetics engine. Defaults are justified in docs/model.md §4.
#include <cstddef>
#include <optional>

namespace shockdem::kinetics {

struct KineticsSettings {
    // CVODE relative tolerance on (lambda, dT_irr) and absolute tolerances per component.
    // rtol = 1e-6: lambda to ~1e-6 moves an element radius (Eq. 12) by ~3e-8 relative and dG (through T_r) by
    // ~1e-5 J/g, three orders below anything the DEM resolves. atol_lambda = rtol x 1e-3: the relative accuracy
    // then holds down to the second-order start value lambda = 0.001 (below it the absolute floor would
    // dominate and, since the logistic law carries relative errors unchanged, set the final error); a first-order
    // element starting at lambda = 0 needs an absolute floor in any case. atol_dT = rtol x 1 K.
    double rtol = 1.0e-6;
    double atol_lambda = 1.0e-9;
    double atol_dT_K = 1.0e-6;
    // Internal steps allowed for one element over one mechanical step (CVodeSetMaxNumSteps). Exceeding it is a
    // CVODE failure reported with the element's state, never a silent clamp.
    long max_internal_steps = 5000;
    // Highest BDF order (CVODE's default, 5). Measured in `bench kinetics`: order 3 was within timing noise of 5
    // on the active path and 3x less accurate, order 2 needed 3x more internal steps; docs/model.md §4.
    int max_order = 5;
    // Study switch for benchmarks only: re-initialise every integrated element's solver at every mechanical
    // step (what engineering-notes.md measured as ~7x slower and less accurate). Off in the engine's design.
    bool reinit_every_step = false;
    // Let CVODE step past the end of a mechanical step and interpolate there while an element's heating q is
    // unchanged (kinetics_engine.cpp). Off: a stop time at every step end (>= 1 internal step per step).
    bool step_past_end = true;
    // Memory layout of the live solvers (docs/model.md §4). On: each solver's N_Vectors in one contiguous
    // arena with a shared length-2 ops table (compact_nvector.hpp), and the engine prefetches the solver of
    // the element two ahead while it integrates the current one. Off: SUNDIALS' serial vectors and no
    // prefetch, the previous design, kept as a study switch so `bench kinetics` can show both.
    bool compact_solvers = true;
    // First-order completion: lambda approaches its bound (1 forward, 0 reverse) only asymptotically, so without
    // a cut-off every transformed element would stay on the CVODE path forever. The bound root function fires
    // once lambda is within `completion` of the bound and lambda is then set exactly to it (docs/model.md §3).
    // Unset: rtol, because the integrator resolves lambda only to ~rtol anyway, so the snap moves lambda by no
    // more than the integration error already allowed. Must lie in [0, 0.5); 0 reproduces the asymptotic law
    // (and the element never leaves CVODE). Second order keeps its finite-time bounds 0.001 / 0.999.
    std::optional<double> completion;
    // Steps on one branch in closed form (branch_solution.hpp): when an element's branch holds at both ends of a
    // mechanical step, with a margin larger than dG's change over the step, and lambda does not reach its bound
    // inside it, the step is the exact solution of Eq. 11 and of d dT_irr/dt = q / c_v(lambda); CVODE integrates
    // only the steps in which a switch or a bound is located (docs/model.md §4). Off: CVODE integrates every
    // step of a transforming element (the reference the verification suite checks the closed forms against).
    bool exact_branch_steps = true;
};

// Counters for one call of KineticsEngine::advance (or their totals over a run).
struct KineticsStats {
    long element_steps = 0;        // elements x mechanical steps seen
    long integrated = 0;           // element-steps that went through CVODE
    long skipped = 0;              // element-steps on the skip path (right-hand side exactly zero over the step)
    long internal_steps = 0;       // CVODE internal steps
    long rhs_evals = 0;            // right-hand-side evaluations
    long jacobian_evals = 0;       // analytic Jacobian evaluations
    long root_evals = 0;           // root (switching) function evaluations
    long root_events = 0;          // branch switches and lambda bounds located by CVODE root finding
    long reinits = 0;              // CVodeReInit calls (activation, branch switch, pressure jump)
    long error_test_failures = 0;  // CVODE local error test failures (recovered by step reduction)
    long nonlinear_failures = 0;   // CVODE Newton convergence failures (recovered by step reduction)
    long band_solves = 0;          // frozen-band pressure solves (once per element that comes to rest)
    long closed_form = 0;          // heated element-steps at rest at both ends: lambda constant, dT_irr linear
    long exact = 0;                // element-steps on a moving branch solved in closed form (exact_branch_steps)
    long exact_events = 0;         // element-steps with a switch or bound, located in closed form (exact_branch_steps)
    long pool_growths = 0;         // CVODE solvers created because the pool had no free one
    long sliding = 0;              // element-steps ended at rest after chattering at a threshold (kinetics_engine.cpp)

    KineticsStats& operator+=(const KineticsStats& o) {
        element_steps += o.element_steps;
        integrated += o.integrated;
        skipped += o.skipped;
        internal_steps += o.internal_steps;
        rhs_evals += o.rhs_evals;
        jacobian_evals += o.jacobian_evals;
        root_evals += o.root_evals;
        root_events += o.root_events;
        reinits += o.reinits;
        error_test_failures += o.error_test_failures;
        nonlinear_failures += o.nonlinear_failures;
        band_solves += o.band_solves;
        closed_form += o.closed_form;
        exact += o.exact;
        exact_events += o.exact_events;
        pool_growths += o.pool_growths;
        sliding += o.sliding;
        return *this;
    }
};

} // namespace shockdem::kinetics
