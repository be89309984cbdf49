// The kinetics engine: frozen/forward/reverse behaviour through CVODE, lambda bounds, the skip path, bulk vs
// single-element agreement, the error paths (CVODE failure, bad inputs), and the paths a DEM driving every element
// every step relies on: the closed-form path of heated elements at rest, the first-order completion snap, pool
// growth, element ids in failure messages, and restart points (checkpoint / restore through visit_state,
// bit-identical continuation).
#include "../thermo/iron_data.hpp"
#include "core/error.hpp"
#include "kinetics/cvode_element_solver.hpp"
#include "kinetics/element_history.hpp"
#include "kinetics/kinetics_engine.hpp"
#include "numerics/brent_root.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

using namespace shockdem;
using kinetics::Branch;
using thermo::KineticsOrder;

namespace {
const double GPa = 1e9;
const double ns = 1e-9;
const double d9 = 9e-6;  // tau = 9 ns
const double tau9 = 9 * ns;

kinetics::ElementModel model(KineticsOrder o = KineticsOrder::First) { return {test::table1_iron(), o, 300.0}; }

// The engine with its elements' lambda: the caller owns lambda (kinetics_engine.hpp), here one vector per engine,
// checkpointed beside the engine's own state.
struct Engine : kinetics::KineticsEngine {
    std::vector<double> lam;
    Engine(kinetics::ElementModel m, std::span<const double> d, kinetics::KineticsSettings s = {}, std::size_t pool = 0)
        : kinetics::KineticsEngine(std::move(m), d, s, pool), lam(size(), initial_lambda()) {}
    std::span<const double> lambda() const { return lam; }
    kinetics::KineticsStats advance(double dt, const kinetics::StepInputs& in, kinetics::BranchEventSink* ev = nullptr) {
        return kinetics::KineticsEngine::advance(dt, in, lam, ev);
    }
    void set_state(std::size_t i, double l, double dT) {
        lam.at(i) = l;
        kinetics::KineticsEngine::set_state(i, dT);
    }
    template <class V>
    void visit_state(V&& v) {
        v("lambda", lam);
        kinetics::KineticsEngine::visit_state(v);
    }
    void state_restored() { kinetics::KineticsEngine::state_restored(lam); }
};

// Every step of a transforming element through CVODE (the closed forms of exact_branch_steps off): the tests of
// CVODE's own behaviour (history, stepping past step ends, the pool) use this.
kinetics::KineticsSettings cvode_only() {
    kinetics::KineticsSettings s;
    s.exact_branch_steps = false;
    return s;
}

// Hold one element at constant p for `steps` steps of dt; returns lambda after each step.
[[gnu::noinline]] std::vector<double> hold(Engine& e, double p, double dt, int steps, double q = 0.0) {
    std::vector<double> p0(e.size(), p), p1(e.size(), p), qq(e.size(), q), out;
    for (int k = 0; k < steps; ++k) {
        e.advance(dt, {p0, p1, qq});
        out.push_back(e.lambda()[0]);
    }
    return out;
}

class EventLog final : public kinetics::BranchEventSink {
public:
    std::vector<kinetics::BranchEvent> events;
    void on_event(const kinetics::BranchEvent& e) override { events.push_back(e); }
};

// A checkpoint archive in memory: the three field types visit_state names.
struct Archive {
    std::map<std::string, std::vector<double>> vd;
    std::map<std::string, std::vector<std::int32_t>> vi;
    std::map<std::string, double> d;
};
struct Saver {
    Archive& a;
    template <class F>
    void operator()(const char* key, F& field) {
        if constexpr (std::is_same_v<F, std::vector<double>>) a.vd[key] = field;
        else if constexpr (std::is_same_v<F, std::vector<std::int32_t>>) a.vi[key] = field;
        else a.d[key] = field;
    }
};
struct Loader {
    const Archive& a;
    template <class F>
    void operator()(const char* key, F& field) {
        if constexpr (std::is_same_v<F, std::vector<double>>) field = a.vd.at(key);
        else if constexpr (std::is_same_v<F, std::vector<std::int32_t>>) field = a.vi.at(key);
        else field = a.d.at(key);
    }
};
} // namespace

TEST_CASE("frozen between the thresholds: lambda exactly unchanged, skip path taken", "[kinetics][engine][branch]") {
    const double d[1] = {d9};
    Engine e(model(), d, {}, 1);
    e.set_state(0, 0.3, 0.0);
    hold(e, 11 * GPa, 0.3 * ns, 50);
    CHECK(e.lambda()[0] == 0.3);
    CHECK(e.branch()[0] == Branch::Frozen);
    CHECK(e.totals().integrated == 0);
    // The first kRestStepsBeforeBand - 1 unheated steps classify their end point; then the band is solved and
    // every further step is skipped.
    CHECK(e.totals().closed_form == kinetics::kRestStepsBeforeBand - 1);
    CHECK(e.totals().skipped == 50 - (kinetics::kRestStepsBeforeBand - 1));
    CHECK(e.totals().band_solves == 1);
    CHECK(e.live_solvers() == 0);
}

TEST_CASE("forward at 20 GPa follows 1 - exp(-t/tau)", "[kinetics][engine][branch]") {
    const double d[1] = {d9};
    Engine e(model(), d, cvode_only(), 1);
    const auto l = hold(e, 20 * GPa, 0.3 * ns, 100);
    for (std::size_t k = 0; k < l.size(); ++k) {
        const double t = 0.3 * ns * static_cast<double>(k + 1);
        // Default rtol 1e-6; kinetics.closed_form bounds the global error by n_steps (rtol + atol); 1e-4 covers
        // ~100 internal steps.
        CHECK(l[k] == Approx(1 - std::exp(-t / (9 * ns))).margin(1e-4));
    }
    CHECK(e.branch()[0] == Branch::Forward);
    CHECK(e.totals().integrated == 100);
}

TEST_CASE("reverse at 5 GPa follows the mirror law lambda0 exp(-t/tau)", "[kinetics][engine][branch]") {
    const double d[1] = {d9};
    Engine e(model(), d, {}, 1);
    e.set_state(0, 0.8, 0.0);
    const auto l = hold(e, 5 * GPa, 0.3 * ns, 100);
    for (std::size_t k = 0; k < l.size(); ++k) {
        const double t = 0.3 * ns * static_cast<double>(k + 1);
        CHECK(l[k] == Approx(0.8 * std::exp(-t / (9 * ns))).margin(1e-4));
    }
    CHECK(e.branch()[0] == Branch::Reverse);
}

TEST_CASE("second order: lambda stops exactly at 0.999 and 0.001, located by root finding", "[kinetics][engine][bounds]") {
    const double d[1] = {d9};
    kinetics::KineticsSettings tight;
    tight.rtol = 1e-10;
    tight.atol_lambda = 1e-13;
    Engine e(model(KineticsOrder::Second), d, tight, 1);
    CHECK(e.lambda()[0] == 0.001);
    // Logistic from 0.001 reaches 0.999 at t = tau ln(0.999 * 0.999 / (0.001 * 0.001)) = 13.81 tau.
    const auto up = hold(e, 20 * GPa, 1.0 * ns, 200);
    for (double l : up) {
        CHECK(l >= 0.001);
        CHECK(l <= 0.999);
    }
    CHECK(e.lambda()[0] == 0.999);
    CHECK(e.branch()[0] == Branch::Forward);
    CHECK(e.totals().root_events == 1);
    // The step containing t_bound is the first one that ends at lambda = 0.999.
    const double t_bound = 9 * ns * std::log(0.999 * 0.999 / (0.001 * 0.001));
    std::size_t first = 0;
    while (up[first] != 0.999) ++first;
    CHECK(static_cast<double>(first + 1) * ns >= t_bound);
    CHECK(static_cast<double>(first) * ns < t_bound);
    // At the bound and forward, the right-hand side is zero: the element rests on the skip path.
    const auto before = e.totals().integrated;
    hold(e, 20 * GPa, 1.0 * ns, 10);
    CHECK(e.totals().integrated == before);
    // Unload to 2 GPa: reverse, down to exactly 0.001.
    const auto down = hold(e, 2 * GPa, 1.0 * ns, 200);
    for (double l : down) {
        CHECK(l >= 0.001);
        CHECK(l <= 0.999);
    }
    CHECK(e.lambda()[0] == 0.001);
    CHECK(e.branch()[0] == Branch::Reverse);
}

TEST_CASE("first order keeps lambda in [0, 1]", "[kinetics][engine][bounds]") {
    const double d[1] = {d9};
    Engine e(model(), d, {}, 1);
    for (double l : hold(e, 40 * GPa, 3 * ns, 100)) {
        CHECK(l >= 0.0);
        CHECK(l <= 1.0);
    }
    CHECK(e.lambda()[0] == Approx(1.0).margin(1e-6));
    for (double l : hold(e, 0.0, 3 * ns, 100)) {
        CHECK(l >= 0.0);
        CHECK(l <= 1.0);
    }
    CHECK(e.lambda()[0] == Approx(0.0).margin(1e-6));
}

TEST_CASE("a pressure jump between steps re-classifies the branch", "[kinetics][engine][branch]") {
    const double d[1] = {d9};
    Engine e(model(), d, {}, 1);
    hold(e, 11 * GPa, 1 * ns, 5);
    CHECK(e.branch()[0] == Branch::Frozen);
    hold(e, 20 * GPa, 1 * ns, 1);
    CHECK(e.branch()[0] == Branch::Forward);
    CHECK(e.lambda()[0] > 0.0);
}

TEST_CASE("many elements in one engine give the single-element results, only active ones are integrated",
          "[kinetics][engine]") {
    const std::size_t n = 6;
    std::vector<double> d(n), p(n), q(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        d[i] = (8.0 + 0.4 * static_cast<double>(i)) * 1e-6;
        p[i] = i % 2 ? 20 * GPa : 11 * GPa;  // odd: forward, even: frozen (at rest)
    }
    Engine bulk(model(), d, {}, n);
    for (int k = 0; k < 30; ++k) {
        const auto st = bulk.advance(0.3 * ns, {p, p, q});
        CHECK(st.integrated + st.exact == 3);     // the forward ones, off CVODE once their branch is clear
        CHECK(st.skipped + st.closed_form == 3);  // the frozen ones: no solver (a band after 32 quiet steps)
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double di[1] = {d[i]};
        Engine one(model(), di, {}, 1);
        hold(one, p[i], 0.3 * ns, 30);
        CHECK(bulk.lambda()[i] == one.lambda()[0]);  // same kernel, same arithmetic
    }
}

TEST_CASE("CVODE failure is a SolverError with the element's state", "[kinetics][engine][errors]") {
    const double d[2] = {d9, d9};
    kinetics::KineticsSettings s = cvode_only();
    s.max_internal_steps = 2;  // far too few for a 100 tau step
    Engine e(model(), d, s, 2);
    const std::vector<double> p{11 * GPa, 20 * GPa}, q{0.0, 0.0};
    try {
        e.advance(900 * ns, {p, p, q});
        FAIL("no SolverError");
    } catch (const SolverError& err) {
        const std::string msg = err.what();
        CHECK_THAT(msg, Catch::Contains("element 1 at t ="));
        CHECK_THAT(msg, Catch::Contains("CVODE failed"));
        CHECK_THAT(msg, Catch::Contains("CV_TOO_MUCH_WORK"));
        CHECK_THAT(msg, Catch::Contains("lambda ="));
        CHECK_THAT(msg, Catch::Contains("p = 20 GPa"));
        CHECK_THAT(msg, Catch::Contains("branch forward"));
    }
}

TEST_CASE("bad inputs are errors, not clamps", "[kinetics][engine][errors]") {
    const double d[2] = {d9, d9};
    Engine e(model(), d, {}, 1);
    const std::vector<double> q{0.0, 0.0};
    const std::vector<double> bad{std::nan(""), 11 * GPa};
    CHECK_THROWS_AS(e.advance(1 * ns, {bad, bad, q}), SolverError);
    const std::vector<double> both_active{20 * GPa, 20 * GPa};
    const std::vector<double> out_of_domain{-40 * GPa, 11 * GPa};
    Engine f(model(), d, {}, 2);
    CHECK_THROWS_WITH(f.advance(1 * ns, {out_of_domain, out_of_domain, q}), Catch::Contains("dG is not finite"));
    CHECK_THROWS_AS(f.advance(-1 * ns, {both_active, both_active, q}), SolverError);
    const double zero_d[1] = {0.0};
    CHECK_THROWS_AS(Engine(model(), zero_d), InputError);
}

TEST_CASE("heating at frozen lambda: dT_irr = q t / c_v, and it can trigger the forward branch", "[kinetics][engine]") {
    const double d[1] = {d9};
    Engine e(model(), d, {}, 1);
    e.set_state(0, 0.0, 0.0);
    // 12.5 GPa at 300 K start is frozen (dG ~ 10 J/g < 13.4); dG rises with T at ~0.05 J/g/K, so ~70 K of
    // heating crosses dG_f. q = 4.414e10 W/kg heats alpha by 100 K per 1000 ns.
    const double q = 4.414e10;
    hold(e, 12.5 * GPa, 10 * ns, 3, q);
    CHECK(e.dT_irr()[0] == Approx(q * 30 * ns / 441.4).epsilon(1e-10));
    CHECK(e.branch()[0] == Branch::Frozen);
    hold(e, 12.5 * GPa, 10 * ns, 200, q);
    CHECK(e.branch()[0] == Branch::Forward);
    CHECK(e.lambda()[0] > 0.0);
}

TEST_CASE("no spurious switch back right after a threshold crossing at tight tolerance", "[kinetics][engine][branch]") {
    // Regression: at rtol 1e-12 CVODE's first step after the frozen -> forward switch is ~1e-23 s, and dG's
    // round-off (~1e-9 J/kg) once read as a falling crossing of dG_f (forward -> frozen with lambda = 5e-15).
    const auto m = model();
    kinetics::ElementHistoryOptions o;
    o.diameter_m = 9.1195912730877982e-06;
    o.dt_s = 0.3 * ns;
    o.settings.rtol = 1e-12;
    o.settings.atol_lambda = 1e-15;
    o.settings.atol_dT_K = 1e-12;
    o.settings.max_internal_steps = 100000;
    const double t[3] = {0.0, 10 * ns, 40 * ns};
    const double p[3] = {0.0, 15613026896.584415, 15613026896.584415};
    const auto r = kinetics::integrate_element_history(m, t, p, o);
    int forward_entries = 0, forward_exits = 0;
    for (const auto& e : r.events) {
        forward_entries += e.to == Branch::Forward;
        forward_exits += e.from == Branch::Forward;
    }
    CHECK(forward_entries == 1);
    CHECK(forward_exits == 0);
    CHECK(r.samples.back().lambda > 0.9);
}

TEST_CASE("heating that changes every step is integrated exactly (no history past the step end is reused)",
          "[kinetics][engine]") {
    // Frozen lambda: dT_irr after the steps is sum(q_k dt) / c_v exactly, whatever CVODE did past a step end
    // while q was unchanged (design: step past the end only while q stays the same).
    const double d[1] = {d9};
    for (bool past : {true, false}) {
        kinetics::KineticsSettings s;
        s.step_past_end = past;
        Engine e(model(), d, s, 1);
        e.set_state(0, 0.5, 0.0);
        const std::vector<double> p{11 * GPa};
        double sum = 0.0;
        const double qs[] = {1e10, 1e10, 1e10, 3e10, 0.0, 0.0, 2e10, 2e10, 5e9, 1e10};
        for (double qk : qs) {
            const std::vector<double> q{qk};
            e.advance(1 * ns, {p, p, q});
            sum += qk * 1 * ns;
        }
        const double cv = 0.5 * (441.4 + 446.0);
        INFO("step_past_end = " << past);
        // BDF is exact for a piecewise-constant right-hand side integrated step by step; 1e-10 relative is
        // round-off over ten steps and CVODE's interpolation of a linear solution.
        CHECK(e.dT_irr()[0] == Approx(sum / cv).epsilon(1e-10));
        CHECK(e.lambda()[0] == 0.5);
    }
}

TEST_CASE("a transforming element whose heating changes every step is not re-initialised every step",
          "[kinetics][engine]") {
    // The coupled DEM's common case: forward branch, q (the damping power) different at every step. CVODE lands
    // on each step end and keeps its history: the only re-initialisations are the activation and at most one after
    // the first change of q (the activation step may step past its end). Same lambda and dT_irr as with a stop
    // time at every step end (which never steps past), to the integrator's tolerance.
    const double d[1] = {d9};
    std::vector<double> lam, dT;
    long reinits[2] = {0, 0};
    for (bool past : {true, false}) {
        kinetics::KineticsSettings s;
        s.step_past_end = past;
        Engine e(model(), d, s, 1);
        const std::vector<double> p{20 * GPa};
        for (int k = 0; k < 60; ++k) {
            const std::vector<double> q{1e10 * (1.0 + 0.1 * (k % 7))};
            e.advance(0.3 * ns, {p, p, q});
        }
        lam.push_back(e.lambda()[0]);
        dT.push_back(e.dT_irr()[0]);
        reinits[past ? 0 : 1] = e.totals().reinits;
    }
    CHECK(reinits[0] <= 2);
    CHECK(reinits[1] <= 1);
    // Both are CVODE solutions of the same problem at the default tolerances: their difference is bounded by the
    // sum of local tolerances over the 60 steps, 60 (rtol |y| + atol): 1.2e-4 in lambda, 9e-5 K in dT_irr (~0.5 K).
    CHECK(lam[0] == Approx(lam[1]).margin(1.2e-4));
    CHECK(dT[0] == Approx(dT[1]).margin(9e-5));
}

TEST_CASE("stepping past the step end agrees with a stop time at every step end", "[kinetics][engine]") {
    const double d[1] = {d9};
    kinetics::KineticsSettings past = cvode_only(), stop = cvode_only();
    stop.step_past_end = false;
    Engine a(model(KineticsOrder::Second), d, past, 1), b(model(KineticsOrder::Second), d, stop, 1);
    const auto la = hold(a, 20 * GPa, 0.3 * ns, 150);
    const auto lb = hold(b, 20 * GPa, 0.3 * ns, 150);
    for (std::size_t k = 0; k < la.size(); ++k) {
        const double t = 0.3 * ns * static_cast<double>(k + 1);
        const double exact = 1.0 / (1.0 + 999.0 * std::exp(-t / (9 * ns)));
        // Both within the n_steps (rtol + atol) bound of kinetics.closed_form (~1e-4 for ~100 steps).
        CHECK(la[k] == Approx(exact).margin(1e-4));
        CHECK(lb[k] == Approx(exact).margin(1e-4));
    }
    CHECK(a.totals().internal_steps < b.totals().internal_steps);
}

TEST_CASE("compact solver: every CVODE work vector lives in the solver's arena", "[kinetics][engine][memory]") {
    // The memory claim of docs/model.md §4: no vector of a live solver falls back to its own heap block.
    kinetics::SundialsContext ctx;
    for (const int order : {5, 1}) {
        kinetics::KineticsSettings s;
        s.max_order = order;
        kinetics::CvodeElementSolver sol(ctx.get(), s);
        CHECK(sol.vectors().heap_fallbacks() == 0);
        CHECK(sol.vectors().slots_used() <= kinetics::CvodeElementSolver::kArenaSlots);
        CHECK(sol.vectors().slots_used() >= 12);  // y, abstol and CVODE's own work vectors are really in it
    }
    kinetics::KineticsSettings serial;
    serial.compact_solvers = false;
    kinetics::CvodeElementSolver old(ctx.get(), serial);
    CHECK(old.vectors().slots_used() == 0);
}

TEST_CASE("compact and serial vectors integrate the same element alike", "[kinetics][engine][memory]") {
    // Same CVODE, same tolerances; only the rounding of the length-2 vector operations differs (a x + b y
    // written out vs the serial vector's special cases). CVODE then takes the same internal steps, and lambda
    // differs by accumulated round-off: ~200 steps x a few ulp of lambda ~ 1e-13; 1e-12 allows 10x that and is
    // six orders below the integration error (~1e-6), so a changed step sequence would show.
    const double d[1] = {d9};
    kinetics::KineticsSettings serial;
    serial.compact_solvers = false;
    for (const auto order : {KineticsOrder::First, KineticsOrder::Second}) {
        Engine a(model(order), d, {}, 1), b(model(order), d, serial, 1);
        const auto la = hold(a, 20 * GPa, 0.3 * ns, 200), lb = hold(b, 20 * GPa, 0.3 * ns, 200);
        double worst = 0.0;
        for (std::size_t k = 0; k < la.size(); ++k) worst = std::max(worst, std::abs(la[k] - lb[k]));
        CHECK(worst <= 1e-12);
        CHECK(a.totals().internal_steps == b.totals().internal_steps);
        CHECK(a.totals().root_events == b.totals().root_events);
    }
}

TEST_CASE("heated at rest: dT = q t / c_v on the closed form and then the rest band, never a solver",
          "[kinetics][engine][closed_form]") {
    const double d[1] = {d9};
    Engine e(model(), d, {}, 1);
    e.set_state(0, 0.3, 0.0);
    const double q = 1.0e10;  // ~0.68 K over the 30 ns below: stays frozen at 11 GPa
    const std::vector<double> p{11 * GPa}, qq{q};
    const int steps = 100;
    for (int k = 0; k < steps; ++k) e.advance(0.3 * ns, {p, p, qq});
    const double cv = e.model().cv(0.3);
    // 100 increments q dt / c_v, each rounded once (0.5 ulp) and summed: <= 100 ulp relative; 1e-13 ~ 450 ulp.
    CHECK(e.dT_irr()[0] == Approx(q * steps * 0.3 * ns / cv).epsilon(1e-13));
    CHECK(e.lambda()[0] == 0.3);
    CHECK(e.branch()[0] == Branch::Frozen);
    // The closed form until the element has been at rest for kRestStepsBeforeBand steps; then one band, whose dT_irr
    // window (kBandHeatingSteps steps of this heating, 1.7 K) holds the remaining 69 steps.
    CHECK(e.totals().closed_form == kinetics::kRestStepsBeforeBand - 1);
    CHECK(e.totals().skipped == steps - (kinetics::kRestStepsBeforeBand - 1));
    CHECK(e.totals().band_solves == 1);
    CHECK(e.totals().integrated == 0);
    CHECK(e.totals().reinits == 0);
    CHECK(e.live_solvers() == 0);
}

TEST_CASE("negligible heating (round-off of a body at rest) is no heating, real heating is",
          "[kinetics][engine][closed_form]") {
    const double d[2] = {d9, d9};
    Engine e(model(), d, {}, 1);
    e.set_state(0, 0.3, 0.0);
    e.set_state(1, 0.3, 0.0);
    const double dt = 0.3 * ns;
    // Element 0: 1e-20 W/kg (the size of the damping power of a lattice at rest), far below the floor
    // kNegligibleHeatingFraction * atol_dT c_v / dt ~ 1.5e-3 W/kg. Element 1: 1e6 W/kg (a weak real heating).
    const std::vector<double> p{11 * GPa, 11 * GPa}, q{1e-20, 1e6};
    const int steps = 50;
    for (int k = 0; k < steps; ++k) e.advance(dt, {p, p, q});
    CHECK(e.dT_irr()[0] == 0.0);
    CHECK(e.dT_irr()[1] == Approx(1e6 * steps * dt / e.model().cv(0.3)).epsilon(1e-13));
    // Both classify their end point for kRestStepsBeforeBand - 1 steps, then take their rest band (element 0's exact,
    // element 1's with a dT_irr window).
    CHECK(e.totals().skipped == 2 * (steps - (kinetics::kRestStepsBeforeBand - 1)));
    CHECK(e.totals().closed_form == 2 * (kinetics::kRestStepsBeforeBand - 1));
    CHECK(e.totals().band_solves == 2);
}

TEST_CASE("closed-form path: a transformed element (lambda = 1, forward) under heat stays off CVODE",
          "[kinetics][engine][closed_form]") {
    const double d[1] = {d9};
    Engine e(model(), d, {}, 1);
    e.set_state(0, 1.0, 0.0);
    const std::vector<double> p{20 * GPa}, q{1.0e9};
    for (int k = 0; k < 20; ++k) e.advance(0.3 * ns, {p, p, q});
    CHECK(e.lambda()[0] == 1.0);
    CHECK(e.branch()[0] == Branch::Forward);
    CHECK(e.totals().closed_form == 20);
    CHECK(e.totals().integrated == 0);
}

TEST_CASE("closed-form path: heating across the forward threshold switches at the crossing time",
          "[kinetics][engine][closed_form]") {
    const auto m = model();
    const double p = 12.5 * GPa;  // frozen at 300 K (dG ~ 10 J/g); ~70 K of heating reaches dG_f = 13.40 J/g
    const double q = 4.414e10;    // alpha heats by 100 K per 1000 ns
    // Reference: lambda = 0 until the crossing, so dT_irr = q t / c_v(0) exactly; the crossing time is the
    // root of dG(p, T_r(p, 0) + q t / c_v(0)) - dG_f (GSL Brent to 1e-15 relative).
    const auto t_ref = numerics::brent_root(
        [&](double t) { return m.driving_force(p, 0.0, q * t / m.cv(0.0)) - m.dG_forward(); }, 0.0, 5000 * ns,
        {0.0, 1e-15, 200});
    REQUIRE(t_ref.has_value());
    const double d[1] = {d9};
    Engine e(m, d, {}, 1);
    EventLog log;
    const std::vector<double> pp{p}, qq{q};
    while (e.time() < *t_ref + 20 * ns) e.advance(0.3 * ns, {pp, pp, qq}, &log);
    REQUIRE(!log.events.empty());
    const auto& ev = log.events.front();
    CHECK(ev.from == Branch::Frozen);
    CHECK(ev.to == Branch::Forward);
    CHECK(!ev.bound);
    // On the frozen branch dT_irr is linear in t, which BDF integrates exactly up to round-off, and CVODE
    // locates the root to 100 uround (|t| + |h|) ~ 1e-14 relative; dG's round-off (~1e-9 J/kg) over its rate
    // (~5 J/kg per ns) is ~1e-10 ns. 1e-10 relative (~0.07 ps at ~700 ns) covers all of these with margin and
    // is five orders below the 0.3 ns step, so a switch at the step end instead would fail.
    CHECK(ev.t_s == Approx(*t_ref).epsilon(1e-10));
    // All steps before the crossing step were at rest (closed form or rest band), none after it (lambda moves on
    // forward); the bands stop short of the crossing by their margin, so the crossing step itself is classified.
    const auto before = static_cast<long>(std::floor(*t_ref / (0.3 * ns)));
    CHECK(e.totals().closed_form + e.totals().skipped == before);
    CHECK(e.totals().skipped > 0);
    CHECK(e.branch()[0] == Branch::Forward);
    CHECK(e.lambda()[0] > 0.5);
}

TEST_CASE("first-order completion: lambda snaps to exactly 1 at t = tau ln(1/completion), then is skipped",
          "[kinetics][engine][completion]") {
    const double d[1] = {d9};
    const std::vector<double> p{20 * GPa}, q{0.0};
    SECTION("completion explicit (1e-4) at tight tolerance: the snap time to 1e-6 tau") {
        kinetics::KineticsSettings s;
        s.rtol = 1e-10;
        s.atol_lambda = 1e-13;
        s.completion = 1e-4;
        Engine e(model(), d, s, 1);
        EventLog log;
        while (e.time() < 12 * tau9) e.advance(0.3 * ns, {p, p, q}, &log);
        REQUIRE(log.events.size() == 1);
        CHECK(log.events[0].bound);
        // 1 - lambda = exp(-t/tau) = completion at t = tau ln(1/completion). A lambda error dl shifts the root
        // by tau dl / completion; at rtol 1e-10 the global error is below ~1e-10 x the ~100 internal steps =
        // 1e-8 (kinetics.closed_form's bound), i.e. 1e-4 tau. 1e-4 tau is the tolerance (9e-13 s).
        CHECK(log.events[0].t_s == Approx(tau9 * std::log(1e4)).margin(1e-4 * tau9));
        CHECK(e.lambda()[0] == 1.0);
    }
    SECTION("default: completion = rtol") {
        Engine e(model(), d, {}, 1);
        EventLog log;
        const double rtol = e.settings().rtol;
        while (e.time() < 1.2 * tau9 * std::log(1 / rtol)) e.advance(0.3 * ns, {p, p, q}, &log);
        REQUIRE(log.events.size() == 1);
        CHECK(log.events[0].bound);
        CHECK(log.events[0].lambda == 1.0);
        // At completion = rtol the root sits where 1 - lambda is as small as the integrator's error: the root
        // fires when CVODE's 1 - lambda = rtol, i.e. at t = tau ln(1/rtol) + tau ln((1 - lambda_cvode) /
        // (1 - lambda_exact)). While CVODE's lambda error stays below rtol (its local tolerance; bench kinetics
        // measures 2.9e-6 as the worst over a whole ramp history, smaller on this contracting law late on), the
        // ratio lies in (1/2, 2) at the root, so the shift is below tau ln 2 = 0.69 tau. (Measured: +0.13 tau.)
        CHECK(log.events[0].t_s == Approx(tau9 * std::log(1 / rtol)).margin(tau9 * std::log(2.0)));
        CHECK(e.lambda()[0] == 1.0);
        CHECK(e.branch()[0] == Branch::Forward);
        // Then it rests: skipped, no live solver, never integrated again.
        const auto integrated = e.totals().integrated, skipped = e.totals().skipped;
        for (int k = 0; k < 10; ++k) e.advance(0.3 * ns, {p, p, q});
        CHECK(e.totals().integrated == integrated);  // the next step solves its rest band, releases the solver
        CHECK(e.totals().skipped == skipped + 10);   // and skips, as do all later ones
        CHECK(e.live_solvers() == 0);
        CHECK(e.lambda()[0] == 1.0);
        // Reverse: unloaded to 0 GPa it runs back and snaps to exactly 0.
        const std::vector<double> p0{0.0};
        for (int k = 0; k < 600; ++k) e.advance(0.3 * ns, {p0, p0, q});
        CHECK(e.lambda()[0] == 0.0);
        CHECK(e.branch()[0] == Branch::Reverse);
        CHECK(e.live_solvers() == 0);
    }
}

TEST_CASE("pool grows on demand: capacity 1, 100 active elements, same results as a large pool bit for bit",
          "[kinetics][engine][pool]") {
    const std::size_t n = 100;
    std::vector<double> d(n), p0(n), p1(n), q(n);
    for (std::size_t i = 0; i < n; ++i) {
        d[i] = (8.0 + 0.02 * static_cast<double>(i)) * 1e-6;
        p0[i] = (16.0 + 0.05 * static_cast<double>(i)) * GPa;
        p1[i] = p0[i];
        q[i] = i % 3 == 0 ? 1e9 : 0.0;
    }
    Engine small(model(), d, cvode_only(), 1), large(model(), d, cvode_only(), n);
    for (int k = 0; k < 40; ++k) {
        const auto a = small.advance(0.3 * ns, {p0, p1, q});
        const auto b = large.advance(0.3 * ns, {p0, p1, q});
        CHECK(a.integrated == static_cast<long>(n));
        CHECK(b.integrated == static_cast<long>(n));
    }
    CHECK(small.pool_capacity() == n);
    CHECK(small.totals().pool_growths == static_cast<long>(n) - 1);
    CHECK(large.totals().pool_growths == 0);
    for (std::size_t i = 0; i < n; ++i) {
        CHECK(small.lambda()[i] == large.lambda()[i]);
        CHECK(small.dT_irr()[i] == large.dT_irr()[i]);
    }
    // Memory report: an element is bytes_per_element() (5 doubles, branch, band, solver index, rest count); a transforming
    // one adds a live solver: 5.5 KB measured by bench kinetics over 2000 solvers (docs/model.md §4). The range
    // allows for another glibc or SUNDIALS build moving it by a factor ~2, not for a unit error (x8, /1000).
    CHECK(small.bytes_per_element() == 5 * sizeof(double) + 1 + 32 + 4 + 1);
#if !defined(__SANITIZE_ADDRESS__)
    // glibc's mallinfo2 does the measuring; under AddressSanitizer (scripts/dev.sh sanitize) malloc is ASan's own
    // and the count is not the solver's size.
    CHECK(small.bytes_per_transforming_element() > 2500);
    CHECK(small.bytes_per_transforming_element() < 12000);
#endif
}

TEST_CASE("failure messages name the element's stable id, p, T, lambda, branch and time", "[kinetics][engine][errors]") {
    const double d[2] = {d9, d9};
    const std::int64_t ids[2] = {7001, 7002};
    SECTION("CVODE failure") {
        kinetics::KineticsSettings s = cvode_only();
        s.max_internal_steps = 2;
        Engine e(model(), d, s, 2);
        e.set_element_ids(ids);
        const std::vector<double> p{11 * GPa, 20 * GPa}, q{0.0, 0.0};
        try {
            e.advance(900 * ns, {p, p, q});
            FAIL("no SolverError");
        } catch (const SolverError& err) {
            const std::string msg = err.what();
            CHECK_THAT(msg, Catch::Contains("element id 7002"));
            CHECK_THAT(msg, Catch::Contains("T = "));
            CHECK_THAT(msg, Catch::Contains("t = "));
        }
    }
    SECTION("non-finite input and dG not finite") {
        Engine e(model(), d, {}, 2);
        e.set_element_ids(ids);
        const std::vector<double> q{0.0, 0.0}, bad{11 * GPa, std::nan("")}, deep{-40 * GPa, 11 * GPa};
        for (const auto* p : {&bad, &deep}) {
            try {
                e.advance(1 * ns, {*p, *p, q});
                FAIL("no SolverError");
            } catch (const SolverError& err) {
                const std::string msg = err.what();
                CHECK_THAT(msg, Catch::Contains(p == &bad ? "element id 7002" : "element id 7001"));
                CHECK_THAT(msg, Catch::Contains(p == &bad ? "non-finite input" : "dG is not finite"));
                for (const char* part : {"lambda = ", "dT_irr = ", "p = ", "T = ", "branch ", "t = "})
                    CHECK_THAT(msg, Catch::Contains(part));
            }
        }
    }
    Engine e(model(), d, {}, 1);
    const std::int64_t one[1] = {5};
    CHECK_THROWS_AS(e.set_element_ids(one), InputError);
}

namespace {
// Ensemble for the restart tests: forward, frozen, heated, reverse elements, and a pressure history that
// crosses both thresholds (per element: base + amplitude sin(2 pi t / period), phases and periods spread).
struct Ensemble {
    std::vector<double> d, base, amp, period, q, lambda0;
    explicit Ensemble(std::size_t n) : d(n), base(n), amp(n), period(n), q(n), lambda0(n) {
        for (std::size_t i = 0; i < n; ++i) {
            const double x = static_cast<double>(i) / static_cast<double>(n);
            d[i] = (8.0 + 2.0 * x) * 1e-6;
            switch (i % 4) {
            case 0: base[i] = 20 * GPa; amp[i] = 2 * GPa; break;    // forward all the time
            case 1: base[i] = 11 * GPa; amp[i] = 0.5 * GPa; break;  // frozen
            case 2: base[i] = 11 * GPa; amp[i] = 8 * GPa; break;    // crosses forward, reverse, frozen
            default: base[i] = 4 * GPa; amp[i] = 1 * GPa; break;    // reverse
            }
            period[i] = (60.0 + 40.0 * x) * ns;
            q[i] = i % 2 ? 2e9 * (1.0 + x) : 0.0;  // heated half (incl. every frozen one of odd index)
            lambda0[i] = i % 4 == 3 ? 0.8 : (i % 8 == 1 ? 0.4 : 0.0);
        }
    }
    std::size_t size() const { return d.size(); }
    double p(std::size_t i, double t) const { return base[i] + amp[i] * std::sin(6.283185307179586 * t / period[i] + i); }
    void init(Engine& e) const {
        const auto& b = e.model().bounds();
        for (std::size_t i = 0; i < size(); ++i) e.set_state(i, std::clamp(lambda0[i], b.min, b.max), 0.0);
    }
    // One mechanical step of dt from the engine's time.
    void step(Engine& e, double dt) const {
        std::vector<double> p0(size()), p1(size());
        for (std::size_t i = 0; i < size(); ++i) {
            p0[i] = p(i, e.time());
            p1[i] = p(i, e.time() + dt);
        }
        e.advance(dt, {p0, p1, q});
    }
};
} // namespace

TEST_CASE("restart point: N steps, restart_point, M steps == N steps, checkpoint, restore, M steps, bit for bit",
          "[kinetics][engine][restart]") {
    // The same body for both integrations of a transforming element: CVODE on every step (live solvers whose
    // history the restart point drops) and the default closed forms (no history; caches and counters only).
    for (const bool cvode : {true, false})
    for (const auto order : {KineticsOrder::First, KineticsOrder::Second}) {
        INFO("cvode on every step: " << cvode);
        const Ensemble ens(64);
        const double dt = 0.3 * ns;
        const int N = 173, M = 211;  // restart point mid-cycle: many elements active, some just switched
        const kinetics::KineticsSettings s = cvode ? cvode_only() : kinetics::KineticsSettings{};
        Engine a(model(order), ens.d, s, 8), b(model(order), ens.d, s, 8);
        ens.init(a);
        ens.init(b);
        for (int k = 0; k < N; ++k) {
            ens.step(a, dt);
            ens.step(b, dt);
        }
        if (cvode) REQUIRE(a.live_solvers() > 0);  // the restart point really drops history
        a.restart_point();
        CHECK(a.live_solvers() == 0);
        Archive ar;
        b.visit_state(Saver{ar});
        // C: a fresh engine (other pool size) with the default state, overwritten from the checkpoint.
        Engine c(model(order), ens.d, s, 3);
        c.visit_state(Loader{ar});
        c.state_restored();
        CHECK(c.time() == a.time());
        for (int k = 0; k < M; ++k) {
            ens.step(a, dt);
            ens.step(c, dt);
        }
        INFO("order " << static_cast<int>(order));
        long forward = 0, reverse = 0, frozen = 0;
        for (std::size_t i = 0; i < ens.size(); ++i) {
            CHECK(a.lambda()[i] == c.lambda()[i]);
            CHECK(a.dT_irr()[i] == c.dT_irr()[i]);
            CHECK(a.branch()[i] == c.branch()[i]);
            forward += a.branch()[i] == Branch::Forward;
            reverse += a.branch()[i] == Branch::Reverse;
            frozen += a.branch()[i] == Branch::Frozen;
        }
        // The ensemble really covers the branches and paths (not a test of trivially resting elements).
        CHECK(forward > 0);
        CHECK(reverse > 0);
        CHECK(frozen > 0);
        CHECK(a.totals().closed_form > 0);
        CHECK(a.totals().root_events > 0);
        CHECK(a.totals().skipped > 0);
    }
}

TEST_CASE("the rest band changes no bit: an engine that may never use one gives the same states", "[kinetics][engine][band]") {
    // A band may only skip steps on which nothing but dT_irr's closed-form increment happens. An engine whose bands are
    // dropped before every step (restart_point(); with the closed forms on, the only other thing it drops is the
    // rest-step count) classifies every step instead: any band that wrongly holds an element past a threshold, or a
    // wrong dT_irr increment on the band, shows as a difference. The ensemble's elements cross both thresholds by
    // pressure and by heating or cooling, slowly (after long stretches at rest, where bands are solved) and quickly.
    for (const auto order : {KineticsOrder::First, KineticsOrder::Second}) {
        INFO("order " << static_cast<int>(order));
        const std::size_t n = 96;
        const Ensemble ens(n);
        Engine a(model(order), ens.d, {}, 4), b(model(order), ens.d, {}, 4);
        ens.init(a);
        ens.init(b);
        // A third of the elements held at a constant pressure 0.05-0.3 GPa inside a threshold (at 300 K, lambda 0.5)
        // and heated (forward) or cooled (reverse) across it: dG moves by ~23 J/(kg K) against ~6 J/kg per MPa, so the
        // 0.02-0.04 K per step reaches the threshold after 100-2500 steps, most of them at rest on a band.
        const auto& m = a.model();
        const auto threshold_p = [&](double target) {
            return *numerics::brent_root([&](double p) { return m.driving_force(p, 0.5, 0.0) - target; }, 0.0, 40 * GPa, {});
        };
        const double p_f = threshold_p(m.dG_forward()), p_b = threshold_p(m.dG_reverse());
        std::vector<double> q = ens.q, hold_p(n, 0.0);
        for (std::size_t i = 0; i < n; i += 3) {
            const double x = static_cast<double>(i) / static_cast<double>(n);
            const bool heat = (i / 3) % 2 == 0;
            hold_p[i] = heat ? p_f - (0.05 + 0.25 * x) * GPa : p_b + (0.05 + 0.25 * x) * GPa;
            q[i] = (heat ? 1.0 : -1.0) * (3e10 + 3e10 * x);
            a.set_state(i, 0.5, 0.0);
            b.set_state(i, 0.5, 0.0);
        }
        const double dt = 0.3 * ns;
        std::vector<double> p0(n), p1(n);
        for (int k = 0; k < 3000; ++k) {
            for (std::size_t i = 0; i < n; ++i) {
                p0[i] = hold_p[i] != 0.0 ? hold_p[i] : ens.p(i, a.time());
                p1[i] = hold_p[i] != 0.0 ? hold_p[i] : ens.p(i, a.time() + dt);
            }
            b.restart_point();
            a.advance(dt, {p0, p1, q});
            b.advance(dt, {p0, p1, q});
        }
        for (std::size_t i = 0; i < n; ++i) {
            INFO("element " << i);
            CHECK(a.lambda()[i] == b.lambda()[i]);
            CHECK(a.dT_irr()[i] == b.dT_irr()[i]);
            CHECK(a.branch()[i] == b.branch()[i]);
        }
        // The bands were really used (and the comparison engine never used one), and elements really switched.
        CHECK(a.totals().skipped > 1000);
        CHECK(b.totals().skipped == 0);
        CHECK(a.totals().root_events > 20);
        std::size_t switched = 0;  // the held elements crossed their threshold
        for (std::size_t i = 0; i < n; i += 3) switched += a.branch()[i] != Branch::Frozen;
        CHECK(switched >= 28);
    }
}

TEST_CASE("state_restored rejects a malformed checkpoint, naming the key", "[kinetics][engine][restart]") {
    const double d[3] = {d9, d9, d9};
    Engine src(model(), d, {}, 1);
    Archive good;
    src.visit_state(Saver{good});
    const auto rejects = [&](Archive ar, const char* key) {
        Engine e(model(), d, {}, 1);
        e.visit_state(Loader{ar});
        CHECK_THROWS_WITH(e.state_restored(), Catch::Contains(key));
    };
    {
        Archive ar = good;
        ar.vd["lambda"][1] = std::nan("");
        rejects(ar, "lambda");
    }
    {
        Archive ar = good;
        ar.vd["kinetics/dT_irr"].pop_back();
        rejects(ar, "kinetics/dT_irr");
    }
    {
        Archive ar = good;
        ar.vi["kinetics/branch"][0] = 3;
        rejects(ar, "kinetics/branch");
    }
    {
        Archive ar = good;
        ar.d["kinetics/time"] = std::nan("");
        rejects(ar, "kinetics/time");
    }
}

// Accuracy cost of restart points (not a pass/fail gate; run with `test_kinetics "[.restart_accuracy]" -s`):
// max |lambda - lambda_ref| over all elements and steps, with a restart point every K steps, against a
// tight-tolerance reference (rtol 1e-12, no restart points) on the same ensemble and steps.
TEST_CASE("restart-point accuracy cost", "[.restart_accuracy]") {
    const Ensemble ens(100);
    const double dt = 0.3 * ns;
    const int steps = 4000;  // 1200 ns: ~15 pressure cycles per element
    for (const auto order : {KineticsOrder::First, KineticsOrder::Second}) {
        kinetics::KineticsSettings tight;
        tight.rtol = 1e-12;
        tight.atol_lambda = 1e-15;
        tight.atol_dT_K = 1e-12;
        tight.max_internal_steps = 100000;
        Engine ref(model(order), ens.d, tight, ens.size());
        ens.init(ref);
        std::vector<std::vector<double>> truth;
        for (int k = 0; k < steps; ++k) {
            ens.step(ref, dt);
            truth.emplace_back(ref.lambda().begin(), ref.lambda().end());
        }
        for (const int K : {0, 2000, 100, 10, 1}) {
            Engine e(model(order), ens.d, {}, ens.size());
            ens.init(e);
            double err = 0.0;
            for (int k = 0; k < steps; ++k) {
                if (K > 0 && k > 0 && k % K == 0) e.restart_point();
                ens.step(e, dt);
                for (std::size_t i = 0; i < ens.size(); ++i) err = std::max(err, std::abs(e.lambda()[i] - truth[k][i]));
            }
            WARN("order " << static_cast<int>(order) << " restart every " << K << " steps: max |lambda - ref| = " << err
                          << ", integrated " << e.totals().integrated << ", internal steps "
                          << e.totals().internal_steps << ", reinits " << e.totals().reinits);
            CHECK(err < 1e-3);
        }
    }
}

TEST_CASE("sliding at a threshold: chattering ends the step at rest and lambda converges to the sliding motion",
          "[kinetics][engine][branch]") {
    // The state of a polycrystal boundary element that used to stop runs ("switched branch more than 64 times in
    // one step"): p = -29.14 GPa, dT_irr = 357 K, heated. There the forward branch lowers dG (through T_r(p, lambda))
    // and the heating raises it, so from lambda = 0.3 the element transforms until dG reaches dG_f and then slides
    // along the threshold. Reference (Filippov): at each time lambda* solves dG(p, lambda*, dT_irr) = dG_f, by Brent
    // on the thermodynamics alone (dT_irr from the engine: on the sliding motion d dT_irr/dt = q / c_v(lambda) still
    // holds, and dG's dependence on it is weak next to lambda's). The rule lags the motion by at most one step, so
    // the error in lambda must fall about linearly with dt.
    const double d[1] = {d9};
    const auto m = model();
    const double p = -29.1374 * GPa, q = 1e10, t_end = 39.2 * ns;
    std::vector<double> err;
    for (int refine : {1, 2, 4}) {
        for (const bool exact : {true, false}) {
            kinetics::KineticsSettings s = exact ? kinetics::KineticsSettings{} : cvode_only();
            Engine e(m, d, s, 1);
            e.set_state(0, 0.3, 356.767);
            const double dt = 0.196 * ns / refine;
            REQUIRE_NOTHROW(hold(e, p, dt, static_cast<int>(std::lround(t_end / dt)), q));
            CHECK(e.totals().sliding > 0);  // the rule was exercised (it is what keeps the run going)
            const double dT = e.dT_irr()[0];
            const auto star = numerics::brent_root([&](double l) { return m.driving_force(p, l, dT) - m.dG_forward(); }, 0.3,
                                                   0.99, {});
            REQUIRE(star.has_value());
            if (exact) err.push_back(std::abs(e.lambda()[0] - *star));
            // Both integrators follow the motion within their lag (measured 5.8e-5 at the decks' dt, both alike to 1e-9).
            CHECK(e.lambda()[0] == Approx(*star).margin(2e-4 / refine));
        }
    }
    // First order in dt: halving dt must shrink the error (ratio ~2; > 1.5 allows for the round-off of the switch
    // times), and it is small already at the polycrystal decks' dt.
    CHECK(err[0] < 2e-4);
    CHECK(err[0] / err[1] > 1.5);
    CHECK(err[1] / err[2] > 1.5);
}
