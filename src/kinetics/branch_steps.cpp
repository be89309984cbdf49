// One mechanical step of an element with its switches and bound in closed form (KineticsSettings::
// exact_branch_steps; kinetics_engine.hpp): each stretch on one branch is the exact solution (branch_solution.hpp;
// lambda constant and dT_irr linear at rest), the bound time is solved analytically, and a threshold crossing is
// located by Brent on dG(t) along that solution, under the same rules as CVODE's root functions
// (cvode_element_solver.cpp: hysteresis when leaving a branch entered at a threshold, the crossing direction decides
// the new branch, completion snaps lambda onto its bound). Within each stretch the end points are classified, with a
// guard (each end further inside the branch than dG moves over the stretch) plus a midpoint check where the guard
// fails: a crossing and re-crossing inside half a step is not resolved (docs/model.md §4, item 4a).
#include "kinetics/kinetics_engine.hpp"

#include "kinetics/branch_solution.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace shockdem::kinetics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

} // namespace


void KineticsEngine::branch_steps(std::size_t i, double t0, double t1, double p0, double p1, double q, double dG_start,
                                  double& lambda, KineticsStats& st, BranchEventSink* events) {
    const auto& bd = model_.bounds();
    const double tau = tau_s_[i];
    const double pdot = (p1 - p0) / (t1 - t0);
    const auto p_at = [&](double t) { return t >= t1 ? p1 : p0 + pdot * (t - t0); };
    const bool second = model_.order() == thermo::KineticsOrder::Second;
    const double c_parent = model_.cv(0.0), c_product = model_.cv(1.0);
    double t = t0, lam = lambda, dT = dT_irr_[i];
    Branch br = branch_[i];
    double f = std::isnan(dG_start) ? model_.driving_force(p0, lam, dT) : dG_start;
    // The state at time ta >= t on the current stretch.
    const auto state_at = [&](double ta) -> BranchState {
        const double s = ta - t;
        if (model_.kinetics_at_rest(br, lam)) return {lam, dT + q * s / model_.cv(lam)};
        const bool fwd = br == Branch::Forward;
        return second ? second_order_branch_solution(lam, dT, s, tau, q, c_parent, c_product, fwd)
                      : first_order_branch_solution(lam, dT, s, tau, q, c_parent, c_product, fwd);
    };
    const auto finish = [&](const BranchState& e, double f_e, double T_e) {
        lambda = e.lambda;
        dT_irr_[i] = e.dT_irr_K;
        branch_[i] = br;
        dG_end_[i] = f_e;
        T_end_[i] = T_e;
        if (solver_of_[i] != kNoSolver) release_solver(i);  // its history no longer describes this element's state
    };
    // The step without an event, the common case: a moving branch that provably holds over the whole step. The
    // bound it drives to (first order: within completion of it) is not reached, and both ends are further inside
    // the branch than dG moves over the step: a crossing and re-crossing inside the step would need dG to turn by
    // more than its own chord, which a step of ~0.02 tau in a smooth p(t), T(t) does not do (the closed form's
    // end-point rule; docs/model.md §4).
    if (!model_.kinetics_at_rest(br, lam)) {
        const bool forward = br == Branch::Forward;
        const BranchState e = state_at(t1);
        if (!(forward ? e.lambda >= bd.max - completion_ : e.lambda <= bd.min + completion_)) {
            double T1 = 0.0;
            const double f1 = model_.driving_force(p1, e.lambda, e.dT_irr_K, T1);
            const double edge = forward ? model_.dG_forward() : model_.dG_reverse();
            const double d0 = forward ? f - edge : edge - f;
            const double d1 = forward ? f1 - edge : edge - f1;
            if (std::min(d0, d1) > std::abs(f1 - f)) {  // also false for a NaN
                finish(e, f1, T1);
                ++st.exact;
                return;
            }
        }
    }
    // How far dG is inside the current branch (negative: the branch is left), with the CVODE root functions'
    // hysteresis for a branch entered at a threshold.
    const auto inside = [&](double dG) {
        switch (br) {
        case Branch::Forward: return dG - (model_.dG_forward() - kSwitchHysteresis_J_kg);
        case Branch::Reverse: return (model_.dG_reverse() + kSwitchHysteresis_J_kg) - dG;
        case Branch::Frozen: break;
        }
        return std::min(model_.dG_forward() - dG, dG - model_.dG_reverse());
    };
    for (int roots = 0;; ++roots) {
        if (roots >= kSlidingAfterSwitches) {
            lambda = lam;
            finish_step_at_rest(i, t, t1, p1, lam, dT, q, st);
            ++st.exact_events;
            return;
        }
        // The bound the moving branch drives to: its time from Eq. 11 (first order: within completion of it).
        double t_end = t1;
        bool bound = false;
        if (!model_.kinetics_at_rest(br, lam)) {
            const bool fwd = br == Branch::Forward;
            double s_b = kInf;
            if (second) {
                const double odds = lam / (1.0 - lam);
                const double target = fwd ? bd.max / (1.0 - bd.max) : bd.min / (1.0 - bd.min);
                s_b = tau * std::abs(std::log(target / odds));
            } else if (completion_ > 0.0) {
                s_b = tau * std::log((fwd ? 1.0 - lam : lam) / completion_);
            }
            if (t + s_b < t1) {
                t_end = t + s_b;
                bound = true;
            }
        }
        BranchState e = state_at(t_end);
        if (bound) e.lambda = br == Branch::Forward ? bd.max : bd.min;
        double T_e = 0.0;
        double f_e = model_.driving_force(p_at(t_end), e.lambda, e.dT_irr_K, T_e);
        if (!std::isfinite(f_e))
            fail(i, t_end, p_at(t_end), e.lambda, e.dT_irr_K, br,
                 model_.driving_force_failure(p_at(t_end)));
        // Is the branch left inside [t, t_end]? At the end, or (guard failing) at the midpoint.
        double t_out = kInf, f_out = f_e;
        if (inside(f_e) < 0.0) {
            t_out = t_end;
        } else if (!(std::min(inside(f), inside(f_e)) > std::abs(f_e - f))) {
            const double tm = 0.5 * (t + t_end);
            const BranchState m = state_at(tm);
            const double f_m = model_.driving_force(p_at(tm), m.lambda, m.dT_irr_K);
            if (inside(f_m) < 0.0) {
                t_out = tm;
                f_out = f_m;
            }
        }
        if (t_out == kInf) {
            if (bound) {
                if (events) events->on_event({i, t_end, p_at(t_end), e.lambda, e.dT_irr_K, br, br, true});
                ++st.root_events;
                t = t_end;
                lam = e.lambda;
                dT = e.dT_irr_K;
                f = f_e;
                if (t < t1) continue;
            }
            finish(e, f_e, T_e);
            break;
        }
        // Locate the first crossing in [t, t_out]: inside() changes sign there (> 0 at t, < 0 at t_out). The new
        // side's end of the final bracket is taken, so dG is already past the threshold there (as CVODE reports a
        // root); to 1e-13 relative in t (CVODE's root finding reaches ~1e-13 too).
        const auto g = [&](double ta) {
            const BranchState s = state_at(ta);
            return inside(model_.driving_force(p_at(ta), s.lambda, s.dT_irr_K));
        };
        const auto br_t = block_of(i).brent.refine(g, t, t_out, {0.0, 1.0e-13, 200});
        const double t_r = br_t.converged && g(br_t.lo) < 0.0 ? br_t.lo : br_t.hi;
        const BranchState r = state_at(t_r);
        const double f_r = model_.driving_force(p_at(t_r), r.lambda, r.dT_irr_K);
        // The threshold crossed decides the new branch (a frozen element leaves through the one dG is past at t_out).
        // The root may sit exactly on it (Brent can find an exact zero): the new branch's hysteresis keeps it there.
        Branch to = Branch::Frozen;
        if (br == Branch::Frozen)
            to = model_.dG_forward() - f_out < f_out - model_.dG_reverse() ? Branch::Forward : Branch::Reverse;
        if (events) events->on_event({i, t_r, p_at(t_r), r.lambda, r.dT_irr_K, br, to, false});
        ++st.root_events;
        t = t_r;
        br = to;
        lam = snap_to_bound(to, r.lambda);
        dT = r.dT_irr_K;
        f = f_r;
    }
    ++st.exact_events;
}

void KineticsEngine::finish_step_at_rest(std::size_t i, double t, double t1, double p1, double lambda, double dT,
                                         double q, KineticsStats& st) {
    const double dT1 = dT + q * (t1 - t) / model_.cv(lambda);
    double T1 = 0.0;
    const double dG1 = model_.driving_force(p1, lambda, dT1, T1);
    if (!std::isfinite(dG1))
        fail(i, t1, p1, lambda, dT1, Branch::Frozen,
             model_.driving_force_failure(p1));
    dT_irr_[i] = dT1;
    // The branch dG says at t1 (it may lie past a threshold): the next step starts on it, as after a pressure jump.
    branch_[i] = model_.classify(dG1);
    dG_end_[i] = dG1;
    T_end_[i] = T1;
    release_solver(i);
    ++st.sliding;
}

} // namespace shockdem::kinetics
