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
//   * Closed-form path. A heated element (q != 0) whose kinetics are at rest at both ends of the step — the
//     branch it carries into the step and classify(dG(p_end, lambda, dT_irr + q dt / c_v)) both leave lambda
//     unmoved — keeps lambda and gets dT_irr += q dt / c_v(lambda), with no solver. Only the end points are
//     classified: dG is not monotone in T at high p (S_eps - S_alpha changes sign near 25-30 GPa), so a
//     crossing of a threshold and back inside one step is not resolved there (docs/model.md §4).
//   * The pool starts with pool_capacity solvers and grows by one whenever an element needs a solver and none
//     is free (creation ~3 us, counted in KineticsStats::pool_growths); it never shrinks.
//   * Restart points (restart_point(), state_restored()): every element's solver history is dropped, so a run
//     continued from a checkpoint written there is bit-identical to the run that only passed the point.
//   * Threads (OpenMP). Elements are stepped in fixed blocks of kBlockElements consecutive elements, and every
//     piece of mutable scratch belongs to a block, not to a thread: its CVODE solver pool with its own SUNContext
//     (SUNDIALS 6 contexts must not be used by two threads at once), its GSL Brent workspace and its statistics.
//     An element's step reads and writes only its own entries, so which thread steps a block, and how many
//     threads there are, cannot change a bit of the result; per-block statistics are summed in block order.
//     advance() steps the blocks in parallel (serially when an event sink is given: the events then arrive in
//     element order); callers that fuse their own per-element work around the engine's use begin_step(),
//     advance_block() and end_step().
// Failure: a CVODE failure on one element throws SolverError naming the element (its stable id once
// set_element_ids was called, else its slot), time and state (lambda, dT_irr, p, T, dG, branch) and the CVODE
// message; the engine state is then undefined for that step. With threads, the failure of the lowest failing
// block is thrown after the parallel loop (within a block the first failing element stops the block), so the
// message is the same for any thread count.
#include "kinetics/cvode_element_solver.hpp"
#include "kinetics/element_model.hpp"
#include "kinetics/kinetics_settings.hpp"

#include <algorithm>
#include <cstdint>
#include <exception>
#include <gsl/gsl_roots.h>
#include <memory>
#include <span>
#include <string>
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
    // t_s is the located crossing on the CVODE path; a switch between two resting branches on the closed-form
    // path (e.g. frozen -> forward at lambda = 1) is only seen at the step end, and reported there.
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
// An element at rest solves its skip band only after this many consecutive unheated steps (before that each
// step classifies its end point, one dG evaluation): elements whose heating flickers on and off at the edge of a
// heated region would otherwise pay a band solve (~40 dG evaluations) for every band their next heated step
// voids (496 k solves in the coupled flyer plate at 1 per unheated step, 17 k at 32).
inline constexpr std::uint8_t kQuietStepsBeforeBand = 32;
// Heating below kNegligibleHeatingFraction * atol_dT_K of dT_irr per mechanical step is taken as none (advance()).
inline constexpr double kNegligibleHeatingFraction = 1.0e-9;

class KineticsEngine {
public:
    // diameters_m: each element's diameter d (tau = d / v_m). pool_capacity: CVODE solvers created up front
    // (0: min(size, 1024)); the pool grows beyond it on demand, so it is an initial size, not a limit.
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
    // T = T_r(p_end, lambda, dT_irr) after the last advance() for the elements whose step evaluated it (the
    // closed-form and exact paths, which classify the step's end); NaN for the others. Saves the caller the
    // same evaluation when lambda, and hence p_end, did not change.
    std::span<const double> temperature_at_end() const { return T_end_; }
    std::span<const Branch> branch() const { return branch_; }
    double temperature(std::size_t i, double p_Pa) const { return model_.temperature(p_Pa, lambda_[i], dT_irr_[i]); }

    // Overwrite one element's state (restart, tests); its solver history is dropped.
    void set_state(std::size_t i, double lambda, double dT_irr_K);

    // Stable element ids (e.g. the DEM's particle ids) for failure messages: "element id N" instead of the slot.
    // Copied; an empty span clears them. Otherwise it must have size() entries (InputError).
    void set_element_ids(std::span<const std::int64_t> ids);

    // Checkpoint / restart. visit_state calls v(key, field) for every piece of state a continuation needs, with
    // field a std::vector<double>&, std::vector<std::int32_t>& or double& (GROMACS-style: one visitor both writes
    // and reads). After a reading visit call state_restored(). CVODE's internal history cannot be saved, so a
    // checkpoint must be taken at a restart point: call restart_point() where the checkpoint is written; the run
    // that continues then is bit-identical to one restored from that checkpoint.
    template <class V>
    void visit_state(V&& v) {
        // Branch and band travel through flat buffers in the archive's types; state_restored() checks them
        // and copies them back.
        io_branch_.resize(branch_.size());
        for (std::size_t i = 0; i < branch_.size(); ++i) io_branch_[i] = static_cast<std::int32_t>(branch_[i]);
        io_band_lo_.resize(band_.size());
        io_band_hi_.resize(band_.size());
        for (std::size_t i = 0; i < band_.size(); ++i) {
            io_band_lo_[i] = band_[i].lo_Pa;
            io_band_hi_[i] = band_[i].hi_Pa;
        }
        v("kinetics/lambda", lambda_);
        v("kinetics/dT_irr", dT_irr_);
        v("kinetics/branch", io_branch_);
        v("kinetics/band_lo", io_band_lo_);
        v("kinetics/band_hi", io_band_hi_);
        v("kinetics/p_last_end", p_last_end_);
        v("kinetics/time", time_);
    }
    // Drop every element's solver history (all solvers back to the pool): the next step of each element that
    // is integrated starts with CVodeReInit, exactly as after a restore.
    void restart_point();
    // After visit_state has read a checkpoint: checks sizes and values (InputError naming the key), restores
    // branch and bands, and releases all solvers. After an InputError the engine must not be stepped (its
    // arrays may have the checkpoint's wrong sizes); build a new one. Run totals (totals()) are not state.
    void state_restored();

    // Advance all elements by dt. Returns this call's statistics (also added to totals()).
    KineticsStats advance(double dt_s, const StepInputs& in, BranchEventSink* events = nullptr);

    // The same step in parts, for a caller that runs its own per-element work block by block around the engine's
    // (the coupling): begin_step() checks the inputs, advance_block(b) steps the elements of block b (blocks may
    // run concurrently; one block never on two threads at once), end_step() moves the clock and adds the summed
    // statistics to totals(). Every block must be advanced exactly once between begin_step() and end_step().
    static constexpr std::size_t kBlockElements = 256;
    struct StepPlan {
        double t0_s = 0.0, t1_s = 0.0;
        double q_floor_W_kg = 0.0;  // heating at or below this is none (advance())
    };
    struct BlockRange {
        std::size_t begin = 0, end = 0;
    };
    std::size_t block_count() const { return blocks_.size(); }
    BlockRange block_range(std::size_t b) const {
        return {b * kBlockElements, std::min(size(), (b + 1) * kBlockElements)};
    }
    StepPlan begin_step(double dt_s, const StepInputs& in) const;
    void advance_block(std::size_t b, const StepPlan& plan, const StepInputs& in, KineticsStats& st,
                       BranchEventSink* events = nullptr);
    void end_step(const StepPlan& plan, const KineticsStats& st);

    const KineticsStats& totals() const { return totals_; }
    // Solvers in the pool now (the constructor's pool_capacity plus those grown on demand).
    std::size_t pool_capacity() const;
    std::size_t live_solvers() const;
    // Heap bytes of per-element arrays (not counting solvers), for the memory report.
    std::size_t bytes_per_element() const;
    // Heap bytes one live CVODE solver adds, i.e. the extra memory of an element off the skip and closed-form
    // paths. Measured on first call (then cached): glibc's in-use heap (mallinfo2) across creating
    // kSolverProbe solvers of this engine's settings, which are then freed; the engine's state is untouched.
    // Many solvers, because glibc's per-thread cache serves up to 7 freed blocks per size without changing
    // the in-use count (bias <= ~3 % at 256). Falls back to the solver's known blocks if the count is unusable.
    std::size_t bytes_per_transforming_element() const;
    static constexpr std::size_t kSolverProbe = 256;

private:
    struct Band {
        double lo_Pa, hi_Pa;  // invalid band: lo = +inf, hi = -inf (fails every containment test)
    };
    static constexpr std::int32_t kNoSolver = -1;
    // The mutable scratch of one block of elements (see "Threads" above). solver_of_ holds indices into the
    // pool of the element's own block.
    struct BrentFree {
        void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
    };
    struct Block {
        // Declared first, destroyed last: the solvers were created in it.
        std::unique_ptr<SundialsContext> ctx;  // created with the block's first solver
        std::vector<std::unique_ptr<CvodeElementSolver>> solvers;
        std::vector<std::int32_t> free;
        // Each solver's hot byte range, by solver index, in one array: reading it does not touch the solver.
        std::vector<CvodeElementSolver::HotSpan> hot;
        std::unique_ptr<gsl_root_fsolver, BrentFree> brent;
    };
    Block& block_of(std::size_t i) { return blocks_[i / kBlockElements]; }

    void step_element(std::size_t i, double t0, double t1, double p0, double p1, double q, KineticsStats& st,
                      BranchEventSink* events);
    // The step of an element on a moving branch in closed form, if the branch provably holds (see
    // KineticsSettings::exact_branch_steps); false: nothing changed, integrate() takes the step.
    bool exact_step(std::size_t i, double t0, double t1, double p0, double p1, double q, double dG_start,
                    KineticsStats& st);
    // The step of element i with its switches and bound located in closed form (kinetics_engine.cpp).
    void closed_form_events_step(std::size_t i, double t0, double t1, double p0, double p1, double q, double dG_start,
                                 KineticsStats& st, BranchEventSink* events);
    template <class G>
    static double crossing_time(gsl_root_fsolver* brent, G&& g, double a, double b);
    void integrate(std::size_t i, double t0, double t1, double p0, double p1, double q, bool restart,
                   KineticsStats& st, BranchEventSink* events);
    Band rest_band(gsl_root_fsolver* brent, Branch b, double lambda, double dT, double p_inside);
    double solve_threshold(gsl_root_fsolver* brent, double lambda, double dT, double dG_target, double lo, double hi,
                           bool& found);
    void release_solver(std::size_t i);
    void release_all_solvers();
    // Ends element i's step at rest from (t, lambda, dT) to t1 (lambda constant, dT_irr linear in the heating), on
    // the branch dG gives at t1: the sliding rule after chattering at a threshold (kinetics_engine.cpp,
    // kSlidingAfterSwitches).
    void finish_step_at_rest(std::size_t i, double t, double t1, double p1, double lambda, double dT, double q,
                             KineticsStats& st);
    std::int32_t grow_pool(Block& blk, KineticsStats& st);
    // lambda set exactly to the bound branch b drives to when within completion of it (first order), else lambda.
    double snap_to_bound(Branch b, double lambda) const;
    std::string element_label(std::size_t i) const;
    [[noreturn]] void fail(std::size_t i, double t, double p, const CvodeElementSolver& s, int flag) const;
    [[noreturn]] void fail_state(std::size_t i, double t, double p, double lambda, double dT, Branch b,
                                 const std::string& what) const;

    ElementModel model_;
    KineticsSettings settings_;
    double completion_;  // settings_.completion resolved (first order), 0 for second order
    double time_;
    double p_search_lo_, p_search_hi_;

    std::vector<double> lambda_, dT_irr_, tau_s_, p_last_end_;
    // dG at (p_last_end_, lambda_, dT_irr_) where the last step evaluated it, NaN where not (a cache, not state:
    // recomputing it gives the same bits, so it is not checkpointed); T_end_: see temperature_at_end().
    std::vector<double> dG_end_, T_end_;
    // Consecutive unheated at-rest steps, up to kQuietStepsBeforeBand (step_element). Reset at restart points and
    // on restore, like the solver histories, so a restored run takes the same paths.
    std::vector<std::uint8_t> quiet_steps_;
    std::vector<Branch> branch_;
    std::vector<Band> band_;
    std::vector<std::int32_t> solver_of_;

    SundialsContext ctx_;  // for bytes_per_transforming_element()'s probe only
    std::vector<Block> blocks_;
    // advance()'s per-block statistics and failures, summed / rethrown in block order after the parallel loop.
    std::vector<KineticsStats> block_stats_;
    std::vector<std::exception_ptr> block_error_;
    mutable std::size_t bytes_per_solver_ = 0;  // bytes_per_transforming_element()'s cache
    std::vector<std::int64_t> ids_;  // stable element ids for messages (empty: slots)
    double min_cv_ = 0.0;            // smallest c_v(lambda) [J/(kg K)], for the negligible-heating floor
    // visit_state's buffers for branch and bands in the archive's types.
    std::vector<std::int32_t> io_branch_;
    std::vector<double> io_band_lo_, io_band_hi_;

    KineticsStats totals_;
};

} // namespace shockdem::kinetics
