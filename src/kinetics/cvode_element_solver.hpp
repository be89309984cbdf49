#pragma once
// One live SUNDIALS CVODE solver (BDF, Newton, dense 2x2, analytic Jacobian, root finding) for the state
// y = (lambda, dT_irr) of one element. The engine keeps a pool of these (grown on demand); in
// the step loop a solver is only re-pointed at an element's inputs (ElementOde) and re-initialised
// (CVodeReInit) on activation, branch switch, pressure jump or restart point.
#include "kinetics/compact_nvector.hpp"
#include "kinetics/element_model.hpp"
#include "kinetics/kinetics_settings.hpp"

#include <array>
#include <cstdint>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nvector.h>

namespace shockdem::kinetics {

// The problem one solver integrates over one mechanical step: p linear in t, q constant, branch fixed.
struct ElementOde {
    const ElementModel* model = nullptr;
    Branch branch = Branch::Frozen;
    double tau_s = 1.0;
    double q_W_kg = 0.0;  // the heating of the step being integrated (the previous step's until set)
    double t0_s = 0.0, p0_Pa = 0.0, pdot_Pa_s = 0.0;
    // Where the bound root function fires: the bound itself for second order, within KineticsSettings::completion
    // of it for first order (whose law reaches the bound only asymptotically).
    double fire_max = 1.0, fire_min = 0.0;
    long rhs_evals = 0, jacobian_evals = 0, root_evals = 0;

    double pressure(double t_s) const { return p0_Pa + pdot_Pa_s * (t_s - t0_s); }
};

// Root functions: g0 = dG - dG_f, g1 = dG - dG_b (thresholds; see kSwitchHysteresis_J_kg), g2 = distance of lambda
// past the point where the branch's bound counts as reached (ElementOde::fire_max forward, fire_min reverse; a
// constant on the frozen branch).
inline constexpr int kRootFunctions = 3;

// Smart-pointer-free RAII wrapper around the SUNDIALS objects one solver needs (SUNDIALS 6 API).
class CvodeElementSolver {
public:
    CvodeElementSolver(SUNContext ctx, const KineticsSettings& settings);
    ~CvodeElementSolver();
    CvodeElementSolver(const CvodeElementSolver&) = delete;
    CvodeElementSolver& operator=(const CvodeElementSolver&) = delete;

    ElementOde& ode() { return ode_; }
    const ElementOde& ode() const { return ode_; }

    // Start a fresh integration history at (t0, lambda, dT_irr): CVodeReInit (counted in stats, which also
    // receive the counters of the history that ends here).
    void restart(double t0_s, double lambda, double dT_irr_K, KineticsStats& stats);
    // Integrate to t_end (CV_NORMAL), never stepping past t_stop. With t_stop = t_end CVODE lands on the step
    // end; with t_stop beyond it CVODE may step past t_end and interpolate (its dense output), so a later call
    // that ends before CVODE's internal time costs no step at all. Returns the CVODE flag (CV_TSTOP_RETURN,
    // CV_SUCCESS, CV_ROOT_RETURN or a negative failure); t_reached and the state are updated.
    int advance(double t_end_s, double t_stop_s, double& t_reached_s);
    // CVODE's internal time t_n (>= the last t_reached when it stepped past it).
    double internal_time() const;
    double lambda() const;
    double dT_irr() const;
    // Directions (+1 rising, -1 falling, 0 none) of the root functions that fired at the last CV_ROOT_RETURN.
    std::array<int, kRootFunctions> roots_found() const;
    // Adds the internal-step and failure counters accumulated since the last harvest or restart.
    void harvest(KineticsStats& stats);
    // This solver's hot memory as one byte range (the object itself, its vectors, CVODE's memory block, the
    // linear and Newton solvers), for the engine to prefetch ahead of use: with thousands of live solvers each
    // one's ~6 KB has left the cache since its last step (docs/model.md §4). Empty (bytes = 0) when the blocks
    // were not adjacent or with compact_solvers off.
    struct HotSpan {
        std::uintptr_t lo = 0;  // an address, not a pointer: the range covers several heap blocks
        std::size_t bytes = 0;
    };
    HotSpan hot_span() const { return span_; }
    // The vector arena (empty with KineticsSettings::compact_solvers off).
    const CompactVectorArena& vectors() const { return arena_; }
    // Arena slots: y, abstol and CVODE's clones of y (Nordsieck array zn[0..max order], ewt, acor, tempv,
    // ftemp, vtemp1-3, Vabstol; the linear and Newton solvers' work vectors): 19 with SUNDIALS 6.4, a test
    // checks they all fit.
    static constexpr std::size_t kArenaSlots = 20;
    // The last error message CVODE reported (empty if none).
    const char* last_error() const { return error_.data(); }

private:
    void destroy();
    void record_span();
    static void error_handler(int code, const char* module, const char* function, char* msg, void* self);

    ElementOde ode_;
    CompactVectorArena arena_;  // declared before the SUNDIALS objects: it must outlive their vectors
    void* mem_ = nullptr;
    N_Vector y_ = nullptr;
    N_Vector abstol_ = nullptr;
    SUNMatrix A_ = nullptr;
    SUNLinearSolver LS_ = nullptr;
    long seen_steps_ = 0, seen_etf_ = 0, seen_ncf_ = 0;
    long seen_rhs_ = 0, seen_jac_ = 0, seen_g_ = 0;
    // Heap span of this solver's blocks (glibc hands them out in order at construction, so they are adjacent).
    HotSpan span_;
    std::array<char, 512> error_{};
};

// One SUNContext per engine (SUNDIALS 6 requires one per thread of use).
class SundialsContext {
public:
    SundialsContext();
    ~SundialsContext();
    SundialsContext(const SundialsContext&) = delete;
    SundialsContext& operator=(const SundialsContext&) = delete;
    SUNContext get() const { return ctx_; }

private:
    SUNContext ctx_ = nullptr;
};

} // namespace shockdem::kinetics
