#include "kinetics/kinetics_engine.hpp"

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "kinetics/branch_solution.hpp"
#include "numerics/brent_root.hpp"
#include "thermo/phase_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cvode/cvode.h>
#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <limits>
#include <malloc.h>
#include <type_traits>

namespace shockdem::kinetics {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Band edges are solved to 1e-12 relative (~0.01 Pa at 10 GPa) and then moved inwards by 1e-9 relative + 1 Pa,
// so the band is always inside the true one: an element the band calls "at rest" is at rest. Near an edge the
// element simply takes the CVODE path, whose root finding locates the switch.
constexpr double kBandRelTol = 1.0e-12;
constexpr double kBandMarginRel = 1.0e-9;
constexpr double kBandMarginAbs_Pa = 1.0;
// Sliding at a threshold. Where a branch's own evolution carries dG back across the threshold it was entered at
// (the forward branch raises dG through T_r(p, lambda) while the heating of the frozen branch lowers it again; seen
// in elements held in deep tension, p ~ -30 GPa, where dG(p, T) is not monotone), the exact solution is a sliding
// motion along the threshold (Filippov): lambda moves only as fast as keeps dG on it, and the switching logic
// alternates ever faster between the two branches. After this many switches in one mechanical step the element
// finishes the step at rest (lambda held, dT_irr heated) and the next step resumes the switching logic: lambda
// follows the sliding motion with a lag of at most one step, an error that vanishes with dt. Ordinary steps
// switch at most a few times (activation, completion, a reverse switch in a release).
constexpr int kSlidingAfterSwitches = 8;
constexpr std::size_t kCacheLine = 64;

struct ThresholdFunction {
    const ElementModel* model;
    double lambda, dT, target;
};
double threshold_residual(double p, void* data) {
    const auto& f = *static_cast<const ThresholdFunction*>(data);
    return f.model->driving_force(p, f.lambda, f.dT) - f.target;
}

} // namespace

// The first time in [a, b] where g (> 0 at a, < 0 at b) changes sign, to 1e-13 relative in t (CVODE's root finding
// reaches ~1e-13 too); the end of the final bracket on the negative side.
template <class G>
double KineticsEngine::crossing_time(gsl_root_fsolver* brent, G&& g, double a, double b) {
    using Fn = std::remove_reference_t<G>;
    gsl_function F{[](double t, void* c) { return (*static_cast<Fn*>(c))(t); }, const_cast<void*>(static_cast<const void*>(&g))};
    if (gsl_root_fsolver_set(brent, &F, a, b) != GSL_SUCCESS) return b;
    for (int it = 0; it < 200; ++it) {
        if (gsl_root_fsolver_iterate(brent) != GSL_SUCCESS) break;
        const double lo = gsl_root_fsolver_x_lower(brent), hi = gsl_root_fsolver_x_upper(brent);
        if (gsl_root_test_interval(lo, hi, 0.0, 1.0e-13) == GSL_SUCCESS) return g(lo) < 0.0 ? lo : hi;
    }
    return gsl_root_fsolver_x_upper(brent);
}


KineticsEngine::KineticsEngine(ElementModel model, std::span<const double> diameters_m, KineticsSettings settings,
                               std::size_t pool_capacity, double t_start_s)
    : model_(std::move(model)), settings_(settings), completion_(0.0), time_(t_start_s) {
    const std::size_t n = diameters_m.size();
    if (!(settings_.rtol > 0.0) || !(settings_.atol_lambda > 0.0) || !(settings_.atol_dT_K > 0.0))
        throw InputError("kinetics: tolerances must be positive");
    const double completion = settings_.completion.value_or(settings_.rtol);
    if (!(completion >= 0.0 && completion < 0.5))
        throw InputError(fmt::format("kinetics: completion must lie in [0, 0.5) (got {})", completion));
    // Second order reaches its bounds 0.001 / 0.999 in finite time: no cut-off there.
    if (model_.order() == thermo::KineticsOrder::First) completion_ = completion;
    if (settings_.max_internal_steps < 1) throw InputError("kinetics: max_internal_steps must be at least 1");
    min_cv_ = std::min(model_.cv(0.0), model_.cv(1.0));  // c_v is linear in lambda
    const auto bracket = thermo::pressure_search_bracket(model_.material());
    p_search_lo_ = std::max(bracket.lo_Pa, kRestBandFloor_Pa);
    p_search_hi_ = bracket.hi_Pa;
    lambda_.assign(n, model_.bounds().initial);
    dT_irr_.assign(n, 0.0);
    tau_s_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        if (!(diameters_m[i] > 0.0) || !std::isfinite(diameters_m[i]))
            throw InputError(fmt::format("kinetics: element {} has diameter {} m; it must be positive", i, diameters_m[i]));
        tau_s_[i] = model_.relaxation_time(diameters_m[i]);
    }
    p_last_end_.assign(n, std::numeric_limits<double>::quiet_NaN());  // NaN: classify at the first step
    quiet_steps_.assign(n, 0);
    dG_end_.assign(n, std::numeric_limits<double>::quiet_NaN());
    T_end_.assign(n, std::numeric_limits<double>::quiet_NaN());
    branch_.assign(n, Branch::Frozen);
    band_.assign(n, Band{kInf, -kInf});
    solver_of_.assign(n, kNoSolver);
    numerics::disable_gsl_abort();  // GSL failures come back as return codes, checked below
    const std::size_t nb = (n + kBlockElements - 1) / kBlockElements;
    blocks_.resize(nb);
    block_stats_.resize(nb);
    block_error_.resize(nb);
    // The initial pool is shared out over the blocks, block b taking cap (b+1)/nb - cap b/nb solvers.
    const std::size_t cap = pool_capacity ? pool_capacity : std::min<std::size_t>(n, 1024);
    for (std::size_t b = 0; b < nb; ++b) {
        Block& blk = blocks_[b];
        blk.brent.reset(gsl_root_fsolver_alloc(gsl_root_fsolver_brent));
        if (!blk.brent) throw SolverError("kinetics: GSL could not allocate a Brent solver");
        const std::size_t c = cap * (b + 1) / nb - cap * b / nb;
        blk.solvers.reserve(c);
        blk.hot.reserve(c);
        blk.free.reserve(c);
        if (c > 0) blk.ctx = std::make_unique<SundialsContext>();
        for (std::size_t s = 0; s < c; ++s) {
            blk.solvers.push_back(std::make_unique<CvodeElementSolver>(blk.ctx->get(), settings_));
            blk.hot.push_back(blk.solvers.back()->hot_span());
            blk.free.push_back(static_cast<std::int32_t>(c - 1 - s));  // reverse: solver 0 is handed out first
        }
    }
}

KineticsEngine::~KineticsEngine() = default;

std::size_t KineticsEngine::pool_capacity() const {
    std::size_t c = 0;
    for (const Block& b : blocks_) c += b.solvers.size();
    return c;
}

std::size_t KineticsEngine::live_solvers() const {
    std::size_t c = 0;
    for (const Block& b : blocks_) c += b.solvers.size() - b.free.size();
    return c;
}

std::size_t KineticsEngine::bytes_per_element() const {
    return 4 * sizeof(double) + sizeof(Branch) + sizeof(Band) + sizeof(std::int32_t) +
           (ids_.empty() ? 0 : sizeof(std::int64_t));
}

std::size_t KineticsEngine::bytes_per_transforming_element() const {
    if (bytes_per_solver_ != 0) return bytes_per_solver_;
    std::vector<std::unique_ptr<CvodeElementSolver>> probe;
    probe.reserve(kSolverProbe);
    const auto before = mallinfo2().uordblks;
    for (std::size_t k = 0; k < kSolverProbe; ++k) probe.push_back(std::make_unique<CvodeElementSolver>(ctx_.get(), settings_));
    const auto after = mallinfo2().uordblks;
    if (after > before) bytes_per_solver_ = (after - before) / kSolverProbe;
    // No usable count (another allocator): a lower bound, the solver object and its arena of 80-byte vector
    // slots (compact_nvector.cpp), without CVODE's own blocks.
    if (bytes_per_solver_ == 0) bytes_per_solver_ = sizeof(CvodeElementSolver) + CvodeElementSolver::kArenaSlots * 80;
    return bytes_per_solver_;
}

void KineticsEngine::set_element_ids(std::span<const std::int64_t> ids) {
    if (!ids.empty() && ids.size() != size())
        throw InputError(fmt::format("kinetics: {} element ids given for {} elements", ids.size(), size()));
    ids_.assign(ids.begin(), ids.end());
}

std::string KineticsEngine::element_label(std::size_t i) const {
    return ids_.empty() ? fmt::format("element {}", i) : fmt::format("element id {}", ids_[i]);
}

double KineticsEngine::snap_to_bound(Branch b, double lambda) const {
    // Second order (completion_ 0) is left alone: its rate already vanishes at and beyond its bounds.
    if (completion_ == 0.0) return lambda;
    const auto& bd = model_.bounds();
    if (b == Branch::Forward && lambda >= bd.max - completion_) return bd.max;
    if (b == Branch::Reverse && lambda <= bd.min + completion_) return bd.min;
    return lambda;
}

void KineticsEngine::release_all_solvers() {
    for (std::size_t i = 0; i < size(); ++i) release_solver(i);
}

void KineticsEngine::restart_point() {
    release_all_solvers();
    std::fill(quiet_steps_.begin(), quiet_steps_.end(), 0);
}

void KineticsEngine::state_restored() {
    const std::size_t n = tau_s_.size();  // the element count fixed at construction (lambda_ was just read)
    const auto check_size = [n](const char* key, std::size_t got) {
        if (got != n)
            throw InputError(fmt::format("kinetics checkpoint: \"{}\" has {} entries for {} elements", key, got, n));
    };
    check_size("kinetics/lambda", lambda_.size());
    check_size("kinetics/dT_irr", dT_irr_.size());
    check_size("kinetics/branch", io_branch_.size());
    check_size("kinetics/band_lo", io_band_lo_.size());
    check_size("kinetics/band_hi", io_band_hi_.size());
    check_size("kinetics/p_last_end", p_last_end_.size());
    const auto bad = [](const char* key, std::size_t i, double v, const char* why) {
        return InputError(fmt::format("kinetics checkpoint: \"{}\" entry {} is {} ({})", key, i, v, why));
    };
    if (!std::isfinite(time_)) throw InputError(fmt::format("kinetics checkpoint: \"kinetics/time\" is {}", time_));
    for (std::size_t i = 0; i < n; ++i) {
        const auto& bd = model_.bounds();
        if (!(lambda_[i] >= bd.min && lambda_[i] <= bd.max))
            throw bad("kinetics/lambda", i, lambda_[i], "outside the bounds of the kinetics order");
        if (!std::isfinite(dT_irr_[i])) throw bad("kinetics/dT_irr", i, dT_irr_[i], "not finite");
        if (io_branch_[i] < 0 || io_branch_[i] > 2)
            throw bad("kinetics/branch", i, io_branch_[i], "not 0 frozen, 1 forward or 2 reverse");
        const double lo = io_band_lo_[i], hi = io_band_hi_[i];
        const bool none = lo == kInf && hi == -kInf;  // the "no band" marker
        if (!none && !(std::isfinite(lo) && std::isfinite(hi) && lo <= hi))
            throw bad(std::isfinite(lo) ? "kinetics/band_hi" : "kinetics/band_lo", i, std::isfinite(lo) ? hi : lo,
                      "neither a finite band lo <= hi nor the no-band marker lo = +inf, hi = -inf");
        // NaN is the "not stepped yet" marker; infinities are not valid pressures.
        if (std::isinf(p_last_end_[i])) throw bad("kinetics/p_last_end", i, p_last_end_[i], "infinite");
    }
    for (std::size_t i = 0; i < n; ++i) {
        branch_[i] = static_cast<Branch>(io_branch_[i]);
        band_[i] = Band{io_band_lo_[i], io_band_hi_[i]};
    }
    std::fill(dG_end_.begin(), dG_end_.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(T_end_.begin(), T_end_.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(quiet_steps_.begin(), quiet_steps_.end(), 0);
    release_all_solvers();
}

void KineticsEngine::set_state(std::size_t i, double lambda, double dT_irr_K) {
    lambda_.at(i) = lambda;
    dT_irr_[i] = dT_irr_K;
    band_[i] = Band{kInf, -kInf};
    p_last_end_[i] = std::numeric_limits<double>::quiet_NaN();
    dG_end_[i] = std::numeric_limits<double>::quiet_NaN();
    release_solver(i);
}

void KineticsEngine::release_solver(std::size_t i) {
    if (solver_of_[i] == kNoSolver) return;
    block_of(i).free.push_back(solver_of_[i]);  // capacity reserved for the whole pool: never reallocates
    solver_of_[i] = kNoSolver;
}

KineticsEngine::StepPlan KineticsEngine::begin_step(double dt_s, const StepInputs& in) const {
    const std::size_t n = size();
    if (!(dt_s > 0.0) || !std::isfinite(dt_s))
        throw SolverError(fmt::format("kinetics: mechanical step must be positive and finite (got {} s)", dt_s));
    if (in.p_start_Pa.size() != n || in.p_end_Pa.size() != n || in.heating_W_kg.size() != n)
        throw SolverError(fmt::format("kinetics: step inputs have {}, {}, {} entries for {} elements", in.p_start_Pa.size(),
                                      in.p_end_Pa.size(), in.heating_W_kg.size(), n));
    // Heating too small to matter is no heating: it would change dT_irr by at most 1e-9 atol_dT over the step
    // (1e-15 K by default; a million steps of it stay three orders below the integrator's own tolerance). The
    // heating of a body at rest is round-off of that size (velocities of ~1e-15 m/s from the forces of an
    // unstrained lattice, conduction between temperatures one ulp apart), and without this floor every such element
    // would take the heated closed-form path (~80 ns) instead of the skip path (~1.5 ns).
    return {time_, time_ + dt_s, kNegligibleHeatingFraction * settings_.atol_dT_K * min_cv_ / dt_s};
}

void KineticsEngine::end_step(const StepPlan& plan, const KineticsStats& st) {
    time_ = plan.t1_s;
    totals_ += st;
}

KineticsStats KineticsEngine::advance(double dt_s, const StepInputs& in, BranchEventSink* events) {
    const StepPlan plan = begin_step(dt_s, in);
    const std::size_t nb = block_count();
    if (events) {
        // Events arrive in element order, from this thread.
        for (std::size_t b = 0; b < nb; ++b) {
            block_stats_[b] = KineticsStats{};
            advance_block(b, plan, in, block_stats_[b], events);
        }
    } else {
        // An exception must not leave the parallel region: each block keeps its own, rethrown below in block order.
#pragma omp parallel for schedule(static, 1) if (nb > 1 && size() >= min_parallel_elements())
        for (std::size_t b = 0; b < nb; ++b) {
            block_stats_[b] = KineticsStats{};
            block_error_[b] = nullptr;
            try {
                advance_block(b, plan, in, block_stats_[b]);
            } catch (...) {
                block_error_[b] = std::current_exception();
            }
        }
        for (std::size_t b = 0; b < nb; ++b)
            if (block_error_[b]) std::rethrow_exception(block_error_[b]);
    }
    KineticsStats st;
    for (std::size_t b = 0; b < nb; ++b) st += block_stats_[b];
    end_step(plan, st);
    return st;
}

void KineticsEngine::advance_block(std::size_t b, const StepPlan& plan, const StepInputs& in, KineticsStats& st,
                                   BranchEventSink* events) {
    const auto [lo, hi] = block_range(b);
    const Block& blk = blocks_[b];
    const double t0 = plan.t0_s, t1 = plan.t1_s, q_floor = plan.q_floor_W_kg;
    st.element_steps += static_cast<long>(hi - lo);
    const double* P0 = in.p_start_Pa.data();
    const double* P1 = in.p_end_Pa.data();
    const double* Q = in.heating_W_kg.data();
    const Band* B = band_.data();
    long skipped = 0;
    const bool prefetch = settings_.compact_solvers;
    for (std::size_t i = lo; i < hi; ++i) {
        // Skip path: no heat and a valid rest band containing p at both ends of the step.
        const double p0 = P0[i], p1 = P1[i];
        const double q = std::abs(Q[i]) <= q_floor ? 0.0 : Q[i];
        if (q == 0.0 && p0 >= B[i].lo_Pa && p0 <= B[i].hi_Pa && p1 >= B[i].lo_Pa && p1 <= B[i].hi_Pa) {
            ++skipped;
            T_end_[i] = std::numeric_limits<double>::quiet_NaN();
            continue;
        }
        // Warm the cache with the live solver (if any) of the element two ahead while this one integrates:
        // one element's integration (~0.7 us) is about the time that solver's ~100 cache lines take to arrive.
        if (prefetch && i + 2 < hi && solver_of_[i + 2] != kNoSolver) {
            const auto& h = blk.hot[static_cast<std::size_t>(solver_of_[i + 2])];
            for (std::size_t o = 0; o < h.bytes; o += kCacheLine)
                __builtin_prefetch(reinterpret_cast<const void*>(h.lo + o));
        }
        step_element(i, t0, t1, p0, p1, q, st, events);
    }
    st.skipped += skipped;
}

void KineticsEngine::step_element(std::size_t i, double t0, double t1, double p0, double p1, double q,
                                  KineticsStats& st, BranchEventSink* events) {
    if (!std::isfinite(p0) || !std::isfinite(p1) || !std::isfinite(q))
        fail_state(i, t0, p0, lambda_[i], dT_irr_[i], branch_[i],
                   fmt::format("got a non-finite input (p_start = {} Pa, p_end = {} Pa, q = {} W/kg)", p0, p1, q));
    Branch br = branch_[i];
    bool restart = false;
    // dG at the start of the step, when the last step left it (same p, lambda, dT_irr): the exact path needs it.
    double dG_start = p0 == p_last_end_[i] ? dG_end_[i] : std::numeric_limits<double>::quiet_NaN();
    dG_end_[i] = std::numeric_limits<double>::quiet_NaN();
    T_end_[i] = std::numeric_limits<double>::quiet_NaN();
    if (p0 != p_last_end_[i]) {
        // First step, or p jumped since the end of the last step: the branch is whatever dG says now.
        const double dG = model_.driving_force(p0, lambda_[i], dT_irr_[i]);
        if (!std::isfinite(dG))
            fail_state(i, t0, p0, lambda_[i], dT_irr_[i], br,
                       fmt::format("dG is not finite at p = {:.6g} GPa (outside the EOS domain p > {:.6g} GPa?)", p0 / 1e9,
                                   model_.material().min_pressure() / 1e9));
        const Branch nb = model_.classify(dG);
        // A switch because p jumped between steps is an event; the first classification (no previous step) is not.
        if (nb != br && events && !std::isnan(p_last_end_[i]))
            events->on_event({i, t0, p0, lambda_[i], dT_irr_[i], br, nb, false});
        br = nb;
        restart = true;
        dG_start = dG;
    }
    // A first-order element that enters a step within completion of the bound its branch drives to (e.g. set
    // there by set_state) is complete: its bound root function could never change sign, so it is set there now.
    lambda_[i] = snap_to_bound(br, lambda_[i]);
    branch_[i] = br;
    p_last_end_[i] = p1;
    const double lam = lambda_[i];
    if (model_.kinetics_at_rest(br, lam)) {
        if (q == 0.0) {
            // Unheated: the skip band, once the element has stayed unheated for kQuietStepsBeforeBand steps.
            if (quiet_steps_[i] < kQuietStepsBeforeBand) ++quiet_steps_[i];
            Band& b = band_[i];
            if (quiet_steps_[i] >= kQuietStepsBeforeBand && !(b.lo_Pa <= b.hi_Pa)) {
                b = rest_band(block_of(i).brent.get(), br, lam, dT_irr_[i], p0);
                ++st.band_solves;
                release_solver(i);
            }
            if (p0 >= b.lo_Pa && p0 <= b.hi_Pa && p1 >= b.lo_Pa && p1 <= b.hi_Pa) {
                ++st.skipped;
                return;
            }
        } else {
            quiet_steps_[i] = 0;
        }
        // Closed-form path: at rest at the start (the branch carried in, which is dG's classification at p0
        // whenever that was last classified there) and at the end, where dT_irr has grown linearly:
        // lambda is constant in between, so d dT_irr/dt = q / c_v(lambda) is constant too. Only the end
        // points are classified: dG(T) is not monotone at high p (S_eps - S_alpha changes sign near
        // 25-30 GPa), so a threshold crossed and re-crossed inside one step is not seen (docs/model.md §4).
        const double dT1 = q == 0.0 ? dT_irr_[i] : dT_irr_[i] + q * (t1 - t0) / model_.cv(lam);
        double T1 = 0.0;
        const double dG1 = model_.driving_force(p1, lam, dT1, T1);
        const Branch b1 = model_.classify(dG1);
        if (std::isfinite(dG1) && model_.kinetics_at_rest(b1, lam)) {
            if (b1 != br && events) events->on_event({i, t1, p1, lam, dT1, br, b1, false});
            dG_end_[i] = dG1;
            T_end_[i] = T1;
            // The band depends on the branch and dT_irr.
            if (q != 0.0 || b1 != br) band_[i] = Band{kInf, -kInf};
            dT_irr_[i] = dT1;
            branch_[i] = b1;
            // Tested here: most elements on this path hold no solver, and release_solver is not inlined.
            if (solver_of_[i] != kNoSolver) release_solver(i);
            ++st.closed_form;
            return;
        }
        band_[i] = Band{kInf, -kInf};
        if (settings_.exact_branch_steps) {
            closed_form_events_step(i, t0, t1, p0, p1, q, dG_start, st, events);
            return;
        }
        integrate(i, t0, t1, p0, p1, q, restart, st, events);
        return;
    }
    band_[i] = Band{kInf, -kInf};
    if (settings_.exact_branch_steps) {
        if (!exact_step(i, t0, t1, p0, p1, q, dG_start, st)) closed_form_events_step(i, t0, t1, p0, p1, q, dG_start, st, events);
        return;
    }
    integrate(i, t0, t1, p0, p1, q, restart, st, events);
}

bool KineticsEngine::exact_step(std::size_t i, double t0, double t1, double p0, double p1, double q, double dG_start,
                                KineticsStats& st) {
    const Branch br = branch_[i];
    const bool forward = br == Branch::Forward;
    const double lam0 = lambda_[i], dT0 = dT_irr_[i];
    const double c_parent = model_.cv(0.0), c_product = model_.cv(1.0);
    const BranchState end = model_.order() == thermo::KineticsOrder::Second
                                ? second_order_branch_solution(lam0, dT0, t1 - t0, tau_s_[i], q, c_parent, c_product, forward)
                                : first_order_branch_solution(lam0, dT0, t1 - t0, tau_s_[i], q, c_parent, c_product, forward);
    // The bound the branch drives to (or, first order, within completion of it) is reached inside the step: CVODE's
    // bound root function locates it.
    const auto& bd = model_.bounds();
    if (forward ? end.lambda >= bd.max - completion_ : end.lambda <= bd.min + completion_) return false;
    // The branch holds at both ends, each further inside it than dG moves over the whole step: a crossing and
    // re-crossing inside the step would need dG to turn by more than its own chord, which a step of ~0.02 tau in a
    // smooth p(t), T(t) does not do (the same end-point rule as the closed-form path above; docs/model.md §4).
    const double f0 = std::isnan(dG_start) ? model_.driving_force(p0, lam0, dT0) : dG_start;
    double T1 = 0.0;
    const double f1 = model_.driving_force(p1, end.lambda, end.dT_irr_K, T1);
    const double edge = forward ? model_.dG_forward() : model_.dG_reverse();
    const double d0 = forward ? f0 - edge : edge - f0;
    const double d1 = forward ? f1 - edge : edge - f1;
    if (!(std::min(d0, d1) > std::abs(f1 - f0))) return false;  // also false for a NaN
    lambda_[i] = end.lambda;
    dT_irr_[i] = end.dT_irr_K;
    dG_end_[i] = f1;
    T_end_[i] = T1;
    if (solver_of_[i] != kNoSolver) release_solver(i);  // its history no longer describes this element's state
    ++st.exact;
    return true;
}

// One mechanical step of element i with its switches and bound in closed form: each stretch on one branch is the
// exact solution (branch_solution.hpp; lambda constant and dT_irr linear at rest), the bound time is solved
// analytically, and a threshold crossing is located by GSL Brent on dG(t) along that solution, under the same rules
// as CVODE's root functions (cvode_element_solver.cpp: hysteresis when leaving a branch entered at a threshold, the
// crossing direction decides the new branch, completion snaps lambda onto its bound). Within each stretch the end
// points are classified, with the guard of exact_step plus a midpoint check where the guard fails: a crossing and
// re-crossing inside half a step is not resolved (docs/model.md §4, item 4a).
void KineticsEngine::closed_form_events_step(std::size_t i, double t0, double t1, double p0, double p1, double q,
                                             double dG_start, KineticsStats& st, BranchEventSink* events) {
    const auto& bd = model_.bounds();
    const double tau = tau_s_[i];
    const double pdot = (p1 - p0) / (t1 - t0);
    const auto p_at = [&](double t) { return t >= t1 ? p1 : p0 + pdot * (t - t0); };
    const bool second = model_.order() == thermo::KineticsOrder::Second;
    const double c_parent = model_.cv(0.0), c_product = model_.cv(1.0);
    double t = t0, lam = lambda_[i], dT = dT_irr_[i];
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
            fail_state(i, t_end, p_at(t_end), e.lambda, e.dT_irr_K, br,
                       fmt::format("dG is not finite at p = {:.6g} GPa (outside the EOS domain p > {:.6g} GPa?)",
                                   p_at(t_end) / 1e9, model_.material().min_pressure() / 1e9));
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
            lambda_[i] = e.lambda;
            dT_irr_[i] = e.dT_irr_K;
            branch_[i] = br;
            dG_end_[i] = f_e;
            T_end_[i] = T_e;
            break;
        }
        // Locate the first crossing in [t, t_out]: inside() changes sign there. The new side's end of the final
        // bracket is taken, so dG is already past the threshold there (as CVODE reports a root).
        const auto g = [&](double ta) {
            const BranchState s = state_at(ta);
            return inside(model_.driving_force(p_at(ta), s.lambda, s.dT_irr_K));
        };
        const double t_r = crossing_time(block_of(i).brent.get(), g, t, t_out);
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
    release_solver(i);
    ++st.exact_events;
}

void KineticsEngine::finish_step_at_rest(std::size_t i, double t, double t1, double p1, double lambda, double dT,
                                         double q, KineticsStats& st) {
    const double dT1 = dT + q * (t1 - t) / model_.cv(lambda);
    double T1 = 0.0;
    const double dG1 = model_.driving_force(p1, lambda, dT1, T1);
    if (!std::isfinite(dG1))
        fail_state(i, t1, p1, lambda, dT1, Branch::Frozen,
                   fmt::format("dG is not finite at p = {:.6g} GPa (outside the EOS domain p > {:.6g} GPa?)", p1 / 1e9,
                               model_.material().min_pressure() / 1e9));
    lambda_[i] = lambda;
    dT_irr_[i] = dT1;
    // The branch dG says at t1 (it may lie past a threshold): the next step starts on it, as after a pressure jump.
    branch_[i] = model_.classify(dG1);
    dG_end_[i] = dG1;
    T_end_[i] = T1;
    release_solver(i);
    ++st.sliding;
}

std::int32_t KineticsEngine::grow_pool(Block& blk, KineticsStats& st) {
    // One more solver: the pool's size is an initial size, never a limit. free keeps room for every solver, so
    // release_solver() never reallocates; it grows geometrically, like solvers and hot.
    if (!blk.ctx) blk.ctx = std::make_unique<SundialsContext>();
    blk.solvers.push_back(std::make_unique<CvodeElementSolver>(blk.ctx->get(), settings_));
    blk.hot.push_back(blk.solvers.back()->hot_span());
    if (blk.free.capacity() < blk.solvers.size()) blk.free.reserve(2 * blk.solvers.size());
    ++st.pool_growths;
    return static_cast<std::int32_t>(blk.solvers.size() - 1);
}

void KineticsEngine::integrate(std::size_t i, double t0, double t1, double p0, double p1, double q, bool restart,
                               KineticsStats& st, BranchEventSink* events) {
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
    if (restart || settings_.reinit_every_step) sol.restart(t0, lambda_[i], dT_irr_[i], st);
    ++st.integrated;
    double t = t0;
    for (int roots = 0;; ++roots) {
        const int flag = sol.advance(t1, t_stop, t);
        if (flag == CV_ROOT_RETURN) {
            if (roots >= kSlidingAfterSwitches && t < t1) {
                // Sliding (see kSlidingAfterSwitches): the rest of the step at rest, as on the closed-form path.
                const double lam = sol.lambda(), dT = sol.dT_irr();
                sol.harvest(st);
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
        if (flag < 0) fail(i, t, ode.pressure(t), sol, flag);
        break;  // CV_TSTOP_RETURN / CV_SUCCESS: t == t1 (reached or interpolated)
    }
    lambda_[i] = sol.lambda();
    dT_irr_[i] = sol.dT_irr();
    branch_[i] = ode.branch;
    sol.harvest(st);
}

double KineticsEngine::solve_threshold(gsl_root_fsolver* brent, double lambda, double dT, double dG_target, double lo,
                                       double hi, bool& found) {
    ThresholdFunction f{&model_, lambda, dT, dG_target};
    found = false;
    const double flo = threshold_residual(lo, &f), fhi = threshold_residual(hi, &f);
    if (!std::isfinite(flo) || !std::isfinite(fhi) || (flo > 0.0) == (fhi > 0.0)) return 0.0;
    if (flo == 0.0 || fhi == 0.0) {
        found = true;
        return flo == 0.0 ? lo : hi;
    }
    gsl_function F{&threshold_residual, &f};
    if (gsl_root_fsolver_set(brent, &F, lo, hi) != GSL_SUCCESS) return 0.0;
    for (int it = 0; it < 200; ++it) {
        if (gsl_root_fsolver_iterate(brent) != GSL_SUCCESS) return 0.0;
        const double a = gsl_root_fsolver_x_lower(brent), b = gsl_root_fsolver_x_upper(brent);
        if (gsl_root_test_interval(a, b, kBandMarginAbs_Pa * 1e-3, kBandRelTol) == GSL_SUCCESS) {
            found = true;
            return gsl_root_fsolver_root(brent);
        }
    }
    return 0.0;
}

// The pressure interval around p_inside in which an element at rest with (lambda, dT) keeps its branch.
// dG(p, T_r(p, lambda) + dT) increases with p between kRestBandFloor_Pa and the bracket top (tested in
// tests/kinetics), so each threshold is crossed at one pressure. A threshold that cannot be bracketed leaves that side open up to the
// bracket end; outside the bracket the element takes the slow path, which checks the EOS domain.
KineticsEngine::Band KineticsEngine::rest_band(gsl_root_fsolver* brent, Branch b, double lambda, double dT,
                                               double p_inside) {
    const auto inward = [](double p_edge, bool lower) {
        const double m = kBandMarginRel * std::abs(p_edge) + kBandMarginAbs_Pa;
        return lower ? p_edge + m : p_edge - m;
    };
    bool found = false;
    Band band{p_search_lo_, p_search_hi_};
    if (!(p_inside > p_search_lo_ && p_inside < p_search_hi_)) return Band{kInf, -kInf};
    if (b == Branch::Frozen || b == Branch::Reverse) {
        // Upper edge: where the element would leave its branch with rising p.
        const double target = b == Branch::Frozen ? model_.dG_forward() : model_.dG_reverse();
        const double p = solve_threshold(brent, lambda, dT, target, p_inside, p_search_hi_, found);
        if (found) band.hi_Pa = inward(p, false);
    }
    if (b == Branch::Frozen || b == Branch::Forward) {
        const double target = b == Branch::Frozen ? model_.dG_reverse() : model_.dG_forward();
        const double p = solve_threshold(brent, lambda, dT, target, p_search_lo_, p_inside, found);
        if (found) band.lo_Pa = inward(p, true);
    }
    return band;
}

void KineticsEngine::fail(std::size_t i, double t, double p, const CvodeElementSolver& s, int flag) const {
    char* name = CVodeGetReturnFlagName(flag);
    const std::string flag_name = name ? name : std::to_string(flag);
    std::free(name);
    const double lam = s.lambda(), dT = s.dT_irr();
    const double T = model_.temperature(p, lam, dT);
    const double dG = model_.gibbs_difference(p, T);
    throw SolverError(fmt::format("kinetics: CVODE failed on {} at t = {:.9g} ns ({}: {}); state lambda = {:.9g}, "
                                  "dT_irr = {:.6g} K, p = {:.6g} GPa, T = {:.6g} K, dG = {:.6g} J/g, branch {}, "
                                  "tau = {:.6g} ns, q = {:.6g} W/kg",
                                  element_label(i), t * 1e9, flag_name, s.last_error()[0] ? s.last_error() : "no message", lam, dT,
                                  p / 1e9, T, dG / 1e3, branch_name(s.ode().branch), s.ode().tau_s * 1e9, s.ode().q_W_kg));
}

void KineticsEngine::fail_state(std::size_t i, double t, double p, double lambda, double dT, Branch b,
                                const std::string& what) const {
    // T and dG may themselves be non-finite here (that can be the failure); they are printed as they are.
    const double T = model_.temperature(p, lambda, dT);
    throw SolverError(fmt::format("kinetics: {} at t = {:.9g} ns {}; state lambda = {:.9g}, dT_irr = {:.6g} K, "
                                  "p = {:.6g} GPa, T = {:.6g} K, branch {}, tau = {:.6g} ns",
                                  element_label(i), t * 1e9, what, lambda, dT, p / 1e9, T, branch_name(b),
                                  tau_s_[i] * 1e9));
}

} // namespace shockdem::kinetics
