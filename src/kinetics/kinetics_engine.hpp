#pragma once
// The per-element kinetics + temperature engine (issue 3; spec §2-3; design in docs/model.md §4).
//
// State, per element: dT_irr and the branch (structure of arrays), and lambda, which the CALLER owns: the engine
// advances it in place in the array each step hands it (the DEM's Particles::lambda, which the pair laws read, or a
// driver's own vector), so an element's product fraction has one home and is checkpointed once. Each mechanical
// step the caller gives, per element, p at the start and at the end of the step (p is linear in t inside the step)
// and the heating power per mass q (conduction + viscous dissipation, held over the step); advance(dt) moves every
// element from t to t + dt.
//
// Paths, cheapest first (the files that hold them):
//   * Rest band (rest_band.cpp). An element whose kinetics are at rest (frozen, or at the lambda bound its branch
//     drives to) keeps its branch while (p, dT_irr) stays inside a box [p_lo, p_hi] x [dT_lo, dT_hi] that depends
//     only on lambda: solved once (GSL Brent) when the element has been at rest for kRestStepsBeforeBand steps, with
//     the thresholds moved inwards by a bound of |d dG/dT| times the box's half-width in dT, so dG stays between the
//     thresholds on the whole box. The skip test is a few loads and compares; a heated element's dT_irr grows by
//     q dt / c_v(lambda) there, the same arithmetic as the closed-form path below. Unheated, the box has no width in
//     dT and the band is the exact threshold band. The box is a cache: the path it takes gives the same bits as the
//     closed form, so it is not checkpointed.
//   * Closed form at rest (kinetics_engine.cpp). A heated element at rest whose end point classifies at rest too:
//     lambda constant, dT_irr += q dt / c_v(lambda). Only the end points are classified: dG is not monotone in T at
//     high p (S_eps - S_alpha changes sign near 25-30 GPa), so a crossing of a threshold and back inside one step
//     is not resolved there (docs/model.md §4).
//   * Branch steps in closed form (branch_steps.cpp; KineticsSettings::exact_branch_steps). Each stretch on one
//     branch is the exact solution of Eq. 11 (branch_solution.hpp); switches and bounds are located by root finding
//     on that solution. A step without an event is the common case and costs one solution and one dG.
//   * CVODE (cvode_steps.cpp), the reference integrator: a pool of live solvers; a solver stays with its element as
//     long as it keeps being integrated, keeping CVODE's order and step-size history across mechanical steps
//     (CVodeSetStopTime at each step end), re-initialised only on activation, branch switch (a root of dG - dG_f,
//     dG - dG_b or the lambda bound) or a pressure jump. Memory: ~5.5 KB per live solver in one contiguous arena
//     (compact_nvector.hpp), prefetched two elements ahead. The pool grows on demand and never shrinks.
//   * Restart points (restart_point(), state_restored()): every element's solver history is dropped, so a run
//     continued from a checkpoint written there is bit-identical to the run that only passed the point.
//   * Threads (OpenMP). Elements are stepped in fixed blocks of kBlockElements consecutive elements, and every
//     piece of mutable scratch belongs to a block, not to a thread: its CVODE solver pool with its own SUNContext
//     (SUNDIALS 6 contexts must not be used by two threads at once), its Brent workspace and its statistics.
//     An element's step reads and writes only its own entries, so which thread steps a block, and how many
//     threads there are, cannot change a bit of the result; per-block statistics are summed in block order.
//     advance() steps the blocks in parallel (serially when an event sink is given: the events then arrive in
//     element order); callers that fuse their own per-element work around the engine's use begin_step(),
//     advance_block() and end_step().
// Failure: one element's failure throws SolverError naming the element (its stable id once set_element_ids was
// called, else its slot), time and state (lambda, dT_irr, p, T, branch; CVODE's message on that path); the engine
// state is then undefined for that step. With threads, the failure of the lowest failing block is thrown after the
// parallel loop (within a block the first failing element stops the block), so the message is the same for any
// thread count.
#include "kinetics/element_model.hpp"
#include "kinetics/kinetics_settings.hpp"
#include "numerics/brent_root.hpp"

#include <algorithm>
#include <cstdint>
#include <exception>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace shockdem::kinetics {

class CvodeElementSolver;
class SundialsContext;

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
    // t_s is the located crossing on the CVODE and branch-step paths; a switch between two resting branches on the
    // closed-form path (e.g. frozen -> forward at lambda = 1) is only seen at the step end, and reported there.
};
class BranchEventSink {
public:
    virtual ~BranchEventSink() = default;
    virtual void on_event(const BranchEvent& e) = 0;
};

// Rest bands never extend below this pressure: above it dG(p, T_r(p, lambda) + dT) increases with p for every
// lambda and dT up to 1500 K (tests/kinetics), so each threshold is crossed once; elements in deeper tension
// take the slower paths every step.
inline constexpr double kRestBandFloor_Pa = -5.0e9;
// An element at rest solves its rest band only after this many consecutive steps at rest without one (before that
// each step classifies its end point, one dG evaluation): elements that come to rest for a few steps only, e.g.
// where the heating flickers at the edge of a heated region or an element chatters between branches, would
// otherwise pay a band solve (~40 dG evaluations) for a band they leave at once (496 k solves in the coupled flyer
// plate at 1 step, 17 k at 32).
inline constexpr std::uint8_t kRestStepsBeforeBand = 32;
// A heated element's band is solved for the dT_irr it reaches in this many steps of its present heating: long
// enough to pay the solve back many times, short enough that the thresholds move inwards by little.
inline constexpr double kBandHeatingSteps = 256.0;
// ... but never wider than this in dT_irr [K] (the thresholds move inwards by |d dG/dT| times the half-width,
// ~75 J/(kg K) for the study's iron: 10 K is ~4 % of the forward threshold).
inline constexpr double kBandMaxWidth_K = 10.0;
// The temperatures the rest band's bound of |d dG/dT| covers [K]; an element outside them takes the closed form.
inline constexpr double kBandTemperatureMin_K = 1.0, kBandTemperatureMax_K = 5.0e4;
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

    std::size_t size() const { return dT_irr_.size(); }
    double time() const { return time_; }
    const ElementModel& model() const { return model_; }
    const KineticsSettings& settings() const { return settings_; }
    // The lambda an element starts with (the caller's array is filled with it).
    double initial_lambda() const { return model_.bounds().initial; }

    std::span<const double> dT_irr() const { return dT_irr_; }
    // T = T_r(p_end, lambda, dT_irr) after the last advance() for the elements whose step evaluated it (the
    // closed-form and branch-step paths, which classify the step's end); NaN for the others. Saves the caller the
    // same evaluation when lambda, and hence p_end, did not change.
    std::span<const double> temperature_at_end() const { return T_end_; }
    std::span<const Branch> branch() const { return branch_; }

    // Sets element i's dT_irr after the caller has set its lambda (restart, tests): the element's caches and solver
    // history are dropped and its next step classifies it afresh.
    void set_state(std::size_t i, double dT_irr_K);

    // Stable element ids (e.g. the DEM's particle ids) for failure messages: "element id N" instead of the slot.
    // Copied; an empty span clears them. Otherwise it must have size() entries (InputError).
    void set_element_ids(std::span<const std::int64_t> ids);

    // Checkpoint / restart. visit_state calls v(key, field) for every piece of state a continuation needs (lambda is
    // the caller's), with field a std::vector<double>&, std::vector<std::int32_t>& or double& (GROMACS-style: one
    // visitor both writes and reads). After a reading visit call state_restored(). CVODE's internal history cannot
    // be saved, so a checkpoint must be taken at a restart point: call restart_point() where the checkpoint is
    // written; the run that continues then is bit-identical to one restored from that checkpoint.
    template <class V>
    void visit_state(V&& v) {
        // The branch travels through a flat buffer in the archive's type; state_restored() checks it and copies it back.
        io_branch_.resize(branch_.size());
        for (std::size_t i = 0; i < branch_.size(); ++i) io_branch_[i] = static_cast<std::int32_t>(branch_[i]);
        v("kinetics/dT_irr", dT_irr_);
        v("kinetics/branch", io_branch_);
        v("kinetics/p_last_end", p_last_end_);
        v("kinetics/time", time_);
    }
    // Drop every element's solver history (all solvers back to the pool) and its rest-band cache: the next step of
    // each element starts as after a restore.
    void restart_point();
    // After visit_state has read a checkpoint: checks sizes and values (InputError naming the key) against the
    // caller's restored lambda, restores the branches and releases all solvers. After an InputError the engine must
    // not be stepped (its arrays may have the checkpoint's wrong sizes); build a new one. Run totals (totals()) are
    // not state.
    void state_restored(std::span<const double> lambda);

    // Advance all elements by dt; lambda (size() entries, the caller's) is advanced in place. Returns this call's
    // statistics (also added to totals()).
    KineticsStats advance(double dt_s, const StepInputs& in, std::span<double> lambda, BranchEventSink* events = nullptr);

    // The same step in parts, for a caller that runs its own per-element work block by block around the engine's
    // (the coupling): begin_step() checks the inputs, advance_block(b) steps the elements of block b (blocks may
    // run concurrently; one block never on two threads at once), end_step() moves the clock and adds the summed
    // statistics to totals(). Every block must be advanced exactly once between begin_step() and end_step().
    static constexpr std::size_t kBlockElements = 256;
    struct StepPlan {
        double t0_s = 0.0, t1_s = 0.0;
        double q_floor_W_kg = 0.0;  // heating at or below this is none (advance())
        StepInputs in;
        std::span<double> lambda;
    };
    struct BlockRange {
        std::size_t begin = 0, end = 0;
    };
    std::size_t block_count() const { return blocks_.size(); }
    BlockRange block_range(std::size_t b) const {
        return {b * kBlockElements, std::min(size(), (b + 1) * kBlockElements)};
    }
    StepPlan begin_step(double dt_s, const StepInputs& in, std::span<double> lambda) const;
    void advance_block(std::size_t b, const StepPlan& plan, KineticsStats& st, BranchEventSink* events = nullptr);
    void end_step(const StepPlan& plan, const KineticsStats& st);

    const KineticsStats& totals() const { return totals_; }
    // Solvers in the pool now (the constructor's pool_capacity plus those grown on demand).
    std::size_t pool_capacity() const;
    std::size_t live_solvers() const;
    // Heap bytes of per-element arrays (not counting solvers), for the memory report.
    std::size_t bytes_per_element() const;
    // Heap bytes one live CVODE solver adds, i.e. the extra memory of an element off the faster paths. Measured on
    // first call (then cached): glibc's in-use heap (mallinfo2) across creating kSolverProbe solvers of this
    // engine's settings, which are then freed; the engine's state is untouched. Many solvers, because glibc's
    // per-thread cache serves up to 7 freed blocks per size without changing the in-use count (bias <= ~3 % at
    // 256). Falls back to the solver's known blocks if the count is unusable.
    std::size_t bytes_per_transforming_element() const;
    static constexpr std::size_t kSolverProbe = 256;

private:
    // The rest band of an element (rest_band.cpp): while lo_Pa <= p <= hi_Pa and dT_lo_K <= dT_irr <= dT_hi_K its
    // branch cannot change. Invalid: lo = +inf, hi = -inf (fails every containment test).
    struct Band {
        double lo_Pa, hi_Pa, dT_lo_K, dT_hi_K;
    };
    static constexpr Band kNoBand{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                                  std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    static constexpr std::int32_t kNoSolver = -1;
    // Sliding at a threshold. Where a branch's own evolution carries dG back across the threshold it was entered at
    // (the forward branch raises dG through T_r(p, lambda) while the heating of the frozen branch lowers it again;
    // seen in elements held in deep tension, p ~ -30 GPa, where dG(p, T) is not monotone), the exact solution is a
    // sliding motion along the threshold (Filippov): lambda moves only as fast as keeps dG on it, and the switching
    // logic alternates ever faster between the two branches. After this many switches in one mechanical step the
    // element finishes the step at rest (lambda held, dT_irr heated; finish_step_at_rest) and the next step resumes
    // the switching logic: lambda follows the sliding motion with a lag of at most one step, an error that vanishes
    // with dt. Ordinary steps switch at most a few times (activation, completion, a reverse switch in a release).
    static constexpr int kSlidingAfterSwitches = 8;
    // The mutable scratch of one block of elements (see "Threads" above). solver_of_ holds indices into the pool of
    // the element's own block.
    struct Block {
        Block();
        ~Block();
        Block(Block&&) noexcept;
        // Declared first, destroyed last: the solvers were created in it.
        std::unique_ptr<SundialsContext> ctx;  // created with the block's first solver
        std::vector<std::unique_ptr<CvodeElementSolver>> solvers;
        std::vector<std::int32_t> free;
        // Each solver's hot byte range, by solver index, in one array: reading it does not touch the solver.
        struct Hot {
            std::uintptr_t lo = 0;
            std::size_t bytes = 0;
        };
        std::vector<Hot> hot;
        numerics::BrentSolver brent;
    };
    Block& block_of(std::size_t i) { return blocks_[i / kBlockElements]; }

    // One element's step: the dispatch over the paths above (kinetics_engine.cpp). lambda: the element's entry in the
    // caller's array.
    void step_element(std::size_t i, double t0, double t1, double p0, double p1, double q, double& lambda,
                      KineticsStats& st, BranchEventSink* events);
    // rest_band.cpp: the box around (p_inside, dT) in which an element at rest on branch b keeps it, for a dT_irr
    // window of [dT - back, dT + ahead]; kNoBand where none can be given.
    Band rest_band(numerics::BrentSolver& brent, Branch b, double lambda, double dT, double back, double ahead,
                   double p_inside) const;
    double solve_threshold(numerics::BrentSolver& brent, double lambda, double dT, double dG_target, double lo, double hi,
                           bool& found) const;
    // branch_steps.cpp: the step of element i with its switches and bound located in closed form.
    void branch_steps(std::size_t i, double t0, double t1, double p0, double p1, double q, double dG_start,
                      double& lambda, KineticsStats& st, BranchEventSink* events);
    // Ends element i's step at rest from (t, lambda, dT) to t1 (lambda constant, dT_irr linear in the heating), on
    // the branch dG gives at t1: the sliding rule after chattering at a threshold (kSlidingAfterSwitches).
    void finish_step_at_rest(std::size_t i, double t, double t1, double p1, double lambda, double dT, double q,
                             KineticsStats& st);
    // cvode_steps.cpp: the step of element i through its CVODE solver.
    void integrate(std::size_t i, double t0, double t1, double p0, double p1, double q, bool restart, double& lambda,
                   KineticsStats& st, BranchEventSink* events);
    std::int32_t grow_pool(Block& blk, KineticsStats& st);
    void create_solvers(Block& blk, std::size_t count);  // the initial pool of a block, all free
    void release_solver(std::size_t i);
    void release_all_solvers();
    // lambda set exactly to the bound branch b drives to when within completion of it (first order), else lambda.
    double snap_to_bound(Branch b, double lambda) const;
    std::string element_label(std::size_t i) const;
    // The one failure message (SolverError): element, time, what went wrong and the state.
    [[noreturn]] void fail(std::size_t i, double t, double p, double lambda, double dT, Branch b,
                           const std::string& what) const;

    ElementModel model_;
    KineticsSettings settings_;
    double completion_;  // settings_.completion resolved (first order), 0 for second order
    double time_;
    double p_search_lo_, p_search_hi_;
    double dG_dT_bound_;  // max |d dG/dT| at fixed p over the band's pressures and temperatures [J/(kg K)]

    std::vector<double> dT_irr_, tau_s_, p_last_end_;
    // dG at (p_last_end_, lambda, dT_irr_) where the last step evaluated it, NaN where not (a cache, not state:
    // recomputing it gives the same bits, so it is not checkpointed); T_end_: see temperature_at_end().
    std::vector<double> dG_end_, T_end_;
    // Consecutive steps at rest without a band, up to kRestStepsBeforeBand (step_element). Reset at restart points and
    // on restore, like the solver histories and the bands.
    std::vector<std::uint8_t> rest_steps_;
    std::vector<Branch> branch_;
    std::vector<Band> band_;
    std::vector<std::int32_t> solver_of_;

    std::vector<Block> blocks_;
    // advance()'s per-block statistics and failures, summed / rethrown in block order after the parallel loop.
    std::vector<KineticsStats> block_stats_;
    std::vector<std::exception_ptr> block_error_;
    mutable std::size_t bytes_per_solver_ = 0;  // bytes_per_transforming_element()'s cache
    std::vector<std::int64_t> ids_;  // stable element ids for messages (empty: slots)
    double min_cv_ = 0.0;            // smallest c_v(lambda) [J/(kg K)], for the negligible-heating floor
    std::vector<std::int32_t> io_branch_;  // visit_state's buffer for the branch in the archive's type

    KineticsStats totals_;
};

} // namespace shockdem::kinetics
