// The kinetics engine: frozen/forward/reverse behaviour through CVODE, lambda bounds, the skip path, bulk vs
// single-element agreement, and the error paths (CVODE failure, bad inputs, pool exhaustion).
#include "../thermo/iron_data.hpp"
#include "core/error.hpp"
#include "kinetics/element_history.hpp"
#include "kinetics/kinetics_engine.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <vector>

using namespace shockdem;
using kinetics::Branch;
using thermo::KineticsOrder;

namespace {
const double GPa = 1e9;
const double ns = 1e-9;
const double d9 = 9e-6;  // tau = 9 ns

kinetics::ElementModel model(KineticsOrder o = KineticsOrder::First) { return {test::table1_iron(), o, 300.0}; }

// Hold one element at constant p for `steps` steps of dt; returns lambda after each step.
[[gnu::noinline]] std::vector<double> hold(kinetics::KineticsEngine& e, double p, double dt, int steps, double q = 0.0) {
    std::vector<double> p0(e.size(), p), p1(e.size(), p), qq(e.size(), q), out;
    for (int k = 0; k < steps; ++k) {
        e.advance(dt, {p0, p1, qq});
        out.push_back(e.lambda()[0]);
    }
    return out;
}
} // namespace

TEST_CASE("frozen between the thresholds: lambda exactly unchanged, skip path taken", "[kinetics][engine][branch]") {
    const double d[1] = {d9};
    kinetics::KineticsEngine e(model(), d, {}, 1);
    e.set_state(0, 0.3, 0.0);
    hold(e, 11 * GPa, 0.3 * ns, 50);
    CHECK(e.lambda()[0] == 0.3);
    CHECK(e.branch()[0] == Branch::Frozen);
    CHECK(e.totals().integrated == 0);
    CHECK(e.totals().skipped == 50);
    CHECK(e.live_solvers() == 0);
}

TEST_CASE("forward at 20 GPa follows 1 - exp(-t/tau)", "[kinetics][engine][branch]") {
    const double d[1] = {d9};
    kinetics::KineticsEngine e(model(), d, {}, 1);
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
    kinetics::KineticsEngine e(model(), d, {}, 1);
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
    kinetics::KineticsEngine e(model(KineticsOrder::Second), d, tight, 1);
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
    kinetics::KineticsEngine e(model(), d, {}, 1);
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
    kinetics::KineticsEngine e(model(), d, {}, 1);
    hold(e, 11 * GPa, 1 * ns, 5);
    CHECK(e.branch()[0] == Branch::Frozen);
    hold(e, 20 * GPa, 1 * ns, 1);
    CHECK(e.branch()[0] == Branch::Forward);
    CHECK(e.lambda()[0] > 0.0);
}

TEST_CASE("many elements in one engine give the single-element results; only active ones are integrated",
          "[kinetics][engine]") {
    const std::size_t n = 6;
    std::vector<double> d(n), p(n), q(n, 0.0);
    for (std::size_t i = 0; i < n; ++i) {
        d[i] = (8.0 + 0.4 * static_cast<double>(i)) * 1e-6;
        p[i] = i % 2 ? 20 * GPa : 11 * GPa;  // odd: forward, even: frozen (at rest)
    }
    kinetics::KineticsEngine bulk(model(), d, {}, n);
    for (int k = 0; k < 30; ++k) {
        const auto st = bulk.advance(0.3 * ns, {p, p, q});
        CHECK(st.integrated == 3);
        CHECK(st.skipped == 3);
    }
    for (std::size_t i = 0; i < n; ++i) {
        const double di[1] = {d[i]};
        kinetics::KineticsEngine one(model(), di, {}, 1);
        hold(one, p[i], 0.3 * ns, 30);
        CHECK(bulk.lambda()[i] == one.lambda()[0]);  // same kernel, same arithmetic
    }
}

TEST_CASE("CVODE failure is a SolverError with the element's state", "[kinetics][engine][errors]") {
    const double d[2] = {d9, d9};
    kinetics::KineticsSettings s;
    s.max_internal_steps = 2;  // far too few for a 100 tau step
    kinetics::KineticsEngine e(model(), d, s, 2);
    const std::vector<double> p{11 * GPa, 20 * GPa}, q{0.0, 0.0};
    try {
        e.advance(900 * ns, {p, p, q});
        FAIL("no SolverError");
    } catch (const SolverError& err) {
        const std::string msg = err.what();
        CHECK_THAT(msg, Catch::Contains("CVODE failed on element 1"));
        CHECK_THAT(msg, Catch::Contains("CV_TOO_MUCH_WORK"));
        CHECK_THAT(msg, Catch::Contains("lambda ="));
        CHECK_THAT(msg, Catch::Contains("p = 20 GPa"));
        CHECK_THAT(msg, Catch::Contains("branch forward"));
    }
}

TEST_CASE("bad inputs and an exhausted pool are errors, not clamps", "[kinetics][engine][errors]") {
    const double d[2] = {d9, d9};
    kinetics::KineticsEngine e(model(), d, {}, 1);
    const std::vector<double> q{0.0, 0.0};
    const std::vector<double> bad{std::nan(""), 11 * GPa};
    CHECK_THROWS_AS(e.advance(1 * ns, {bad, bad, q}), SolverError);
    const std::vector<double> both_active{20 * GPa, 20 * GPa};
    CHECK_THROWS_WITH(e.advance(1 * ns, {both_active, both_active, q}), Catch::Contains("all 1 live CVODE solvers are in use"));
    const std::vector<double> out_of_domain{-40 * GPa, 11 * GPa};
    kinetics::KineticsEngine f(model(), d, {}, 2);
    CHECK_THROWS_WITH(f.advance(1 * ns, {out_of_domain, out_of_domain, q}), Catch::Contains("dG is not finite"));
    CHECK_THROWS_AS(f.advance(-1 * ns, {both_active, both_active, q}), SolverError);
    const double zero_d[1] = {0.0};
    CHECK_THROWS_AS(kinetics::KineticsEngine(model(), zero_d), InputError);
}

TEST_CASE("heating at frozen lambda: dT_irr = q t / c_v, and it can trigger the forward branch", "[kinetics][engine]") {
    const double d[1] = {d9};
    kinetics::KineticsEngine e(model(), d, {}, 1);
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
        kinetics::KineticsEngine e(model(), d, s, 1);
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

TEST_CASE("stepping past the step end agrees with a stop time at every step end", "[kinetics][engine]") {
    const double d[1] = {d9};
    kinetics::KineticsSettings past, stop;
    stop.step_past_end = false;
    kinetics::KineticsEngine a(model(KineticsOrder::Second), d, past, 1), b(model(KineticsOrder::Second), d, stop, 1);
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
        kinetics::KineticsEngine a(model(order), d, {}, 1), b(model(order), d, serial, 1);
        const auto la = hold(a, 20 * GPa, 0.3 * ns, 200), lb = hold(b, 20 * GPa, 0.3 * ns, 200);
        double worst = 0.0;
        for (std::size_t k = 0; k < la.size(); ++k) worst = std::max(worst, std::abs(la[k] - lb[k]));
        CHECK(worst <= 1e-12);
        CHECK(a.totals().internal_steps == b.totals().internal_steps);
        CHECK(a.totals().root_events == b.totals().root_events);
    }
}
