// The CVODE path of the kinetics engine (kinetics_engine.hpp): the pool of live solvers and one element's step
// through its solver, the reference integrator the closed forms are checked against. The only engine file that
// talks to CVODE.
#include "kinetics/kinetics_engine.hpp"

#include "kinetics/cvode_element_solver.hpp"

#include <cstdlib>
#include <cvode/cvode.h>
#include <fmt/format.h>
#include <malloc.h>

namespace shockdem::kinetics {

KineticsEngine::Block::Block() = default;
KineticsEngine::Block::~Block() = default;
KineticsEngine::Block::Block(Block&&) noexcept = default;
KineticsEngine::~KineticsEngine() = default;

std::int32_t KineticsEngine::grow_pool(Block& blk, KineticsStats& st) {
    // One more solver: the pool's size is an initial size, never a limit. free keeps room for every solver, so
    // release_solver() never reallocates; it grows geometrically, like solvers and hot.
    if (!blk.ctx) blk.ctx = std::make_unique<SundialsContext>();
    blk.solvers.push_back(std::make_unique<CvodeElementSolver>(blk.ctx->get(), settings_));
    const auto h = blk.solvers.back()->hot_span();
    blk.hot.push_back({h.lo, h.bytes});
    if (blk.free.capacity() < blk.solvers.size()) blk.free.reserve(2 * blk.solvers.size());
    ++st.pool_growths;
    return static_cast<std::int32_t>(blk.solvers.size() - 1);
}

void KineticsEngine::create_solvers(Block& blk, std::size_t count) {
    blk.solvers.reserve(count);
    blk.hot.reserve(count);
    blk.free.reserve(count);
    KineticsStats unused;  // the initial pool is not growth
    for (std::size_t s = 0; s < count; ++s) grow_pool(blk, unused);
    for (std::size_t s = 0; s < count; ++s) blk.free.push_back(static_cast<std::int32_t>(count - 1 - s));  // solver 0 first
}

std::size_t KineticsEngine::bytes_per_transforming_element() const {
    if (bytes_per_solver_ != 0) return bytes_per_solver_;
    SundialsContext ctx;
    std::vector<std::unique_ptr<CvodeElementSolver>> probe;
    probe.reserve(kSolverProbe);
    const auto before = mallinfo2().uordblks;
    for (std::size_t k = 0; k < kSolverProbe; ++k) probe.push_back(std::make_unique<CvodeElementSolver>(ctx.get(), settings_));
    const auto after = mallinfo2().uordblks;
    if (after > before) bytes_per_solver_ = (after - before) / kSolverProbe;
    // No usable count (another allocator): a lower bound, the solver object and its arena of 80-byte vector
    // slots (compact_nvector.cpp), without CVODE's own blocks.
    if (bytes_per_solver_ == 0) bytes_per_solver_ = sizeof(CvodeElementSolver) + CvodeElementSolver::kArenaSlots * 80;
    return bytes_per_solver_;
}

void KineticsEngine::integrate(std::size_t i, double t0, double t1, double p0, double p1, double q, bool restart,
                               double& lambda, KineticsStats& st, BranchEventSink* events) {
    Block& blk = block_of(i);
    std::int32_t s = solver_of_[i];
    if (s == kNoSolver) {
        if (blk.free.empty()) {
            s = grow_pool(blk, st);
        } else {
            s = blk.free.back();
            blk.free.pop_back();
        }
        solver_of_[i] = s;
        restart = true;
    }
    CvodeElementSolver& sol = *blk.solvers[static_cast<std::size_t>(s)];
    ElementOde& ode = sol.ode();
    // Step past the step end? On one branch the right-hand side depends on q only (not on p), so while q stays
    // the same CVODE may take steps longer than the mechanical step and interpolate at its end; a later step
    // that ends inside CVODE's last internal step then costs only the interpolation and the root check on
    // [t0, t1] (which uses p of this step only). When q changes, the history beyond t0 was computed with the
    // old q: restart at t0 if CVODE had stepped past it, and land on t1 exactly (stop time) so a q that keeps
    // changing costs no restarts. The landing follows every change of q, also the one that forced a restart:
    // stepping past again right after it would make the next change (the damping power of a shocked element
    // changes every step) restart again, a CVodeReInit per step (seen: 1.4 M re-inits in 1.4 M element-steps of
    // the coupled flyer plate). A fresh history (activation, branch switch, pressure jump) may step past.
    const bool heating_changed = !restart && ode.q_W_kg != q;
    if (heating_changed && sol.internal_time() > t0) restart = true;
    ode.model = &model_;
    ode.branch = branch_[i];
    ode.tau_s = tau_s_[i];
    ode.q_W_kg = q;
    ode.t0_s = t0;
    ode.p0_Pa = p0;
    ode.pdot_Pa_s = (p1 - p0) / (t1 - t0);
    ode.fire_max = model_.bounds().max - completion_;
    ode.fire_min = model_.bounds().min + completion_;
    const bool past_end = settings_.step_past_end && !heating_changed && !settings_.reinit_every_step;
    // Far enough never to bind (a thousand relaxation times), finite so CVODE's tstop logic stays valid.
    const double t_stop = past_end ? t1 + 1000.0 * tau_s_[i] : t1;
    if (restart || settings_.reinit_every_step) sol.restart(t0, lambda, dT_irr_[i], st);
    ++st.integrated;
    double t = t0;
    for (int roots = 0;; ++roots) {
        const int flag = sol.advance(t1, t_stop, t);
        if (flag == CV_ROOT_RETURN) {
            if (roots >= kSlidingAfterSwitches && t < t1) {
                // Sliding (see kSlidingAfterSwitches): the rest of the step at rest, as on the branch-step path.
                const double lam = sol.lambda(), dT = sol.dT_irr();
                sol.harvest(st);
                lambda = lam;
                finish_step_at_rest(i, t, t1, p1, lam, dT, q, st);
                return;
            }
            ++st.root_events;
            const auto dirs = sol.roots_found();
            const Branch from = ode.branch;
            double lam = sol.lambda();
            const double dT = sol.dT_irr();
            // The root is reported just past the crossing, so dG is already on the new side; the crossing
            // direction decides exact ties.
            Branch to = model_.classify(model_.driving_force(ode.pressure(t), lam, dT));
            if (dirs[0] != 0) to = dirs[0] > 0 ? Branch::Forward : Branch::Frozen;
            if (dirs[1] != 0) to = dirs[1] < 0 ? Branch::Reverse : Branch::Frozen;
            const bool bound = dirs[2] != 0;
            // lambda reached the bound its branch drives to (second order), or came within completion of it
            // (first order): it stops exactly there (Eq. 11 bounds). The root is located to CVODE's root
            // tolerance and completion is ~rtol, so this moves lambda by no more than the integration error.
            if (bound) lam = from == Branch::Forward ? model_.bounds().max : model_.bounds().min;
            // Entering a branch within completion of its bound (e.g. forward again just below 1): complete now,
            // since that bound function starts past its root and could never fire.
            lam = snap_to_bound(to, lam);
            if (events) events->on_event({i, t, ode.pressure(t), lam, dT, from, to, bound});
            ode.branch = to;
            sol.restart(t, lam, dT, st);
            if (t >= t1) break;
            continue;
        }
        if (flag < 0) {
            char* name = CVodeGetReturnFlagName(flag);
            const std::string flag_name = name ? name : std::to_string(flag);
            std::free(name);
            fail(i, t, ode.pressure(t), sol.lambda(), sol.dT_irr(), ode.branch,
                 fmt::format("CVODE failed ({}: {}; q = {:.6g} W/kg)", flag_name,
                             sol.last_error()[0] ? sol.last_error() : "no message", ode.q_W_kg));
        }
        break;  // CV_TSTOP_RETURN / CV_SUCCESS: t == t1 (reached or interpolated)
    }
    lambda = sol.lambda();
    dT_irr_[i] = sol.dT_irr();
    branch_[i] = ode.branch;
    sol.harvest(st);
}

} // namespace shockdem::kinetics
