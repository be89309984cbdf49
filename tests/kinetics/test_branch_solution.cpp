// The closed forms of one branch (kinetics/branch_solution.hpp) against a numerical integration of the same two
// ODEs, and the engine's exact path against CVODE on the same problems (exact_branch_steps on vs off).
#include "../thermo/iron_data.hpp"
#include "kinetics/branch_solution.hpp"
#include "kinetics/kinetics_engine.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

using namespace shockdem;
using kinetics::Branch;
using thermo::KineticsOrder;

namespace {
const double GPa = 1e9;
const double ns = 1e-9;
// Table 1 c_v of alpha and epsilon [J/(kg K)].
const double c_alpha = 441.4, c_eps = 446.0;

// Classical RK4 with n steps on (lambda, dT): y' = (r(lambda), q / c_v(lambda)). Its error is ~ (s/n)^4 times the
// fourth derivative; with n = 20000 over s <= 3 tau that is below 1e-16 relative, far under the tolerances below.
kinetics::BranchState rk4(bool second, bool forward, double lambda0, double s, double tau, double q) {
    const auto f = [&](double lam, double& dl, double& dT) {
        const double r = second ? lam * (1.0 - lam) : (forward ? 1.0 - lam : lam);
        dl = (forward ? r : -r) / tau;
        dT = q / (c_alpha + lam * (c_eps - c_alpha));
    };
    const int n = 20000;
    const double h = s / n;
    double lam = lambda0, T = 0.0;
    for (int k = 0; k < n; ++k) {
        double l1, t1, l2, t2, l3, t3, l4, t4;
        f(lam, l1, t1);
        f(lam + 0.5 * h * l1, l2, t2);
        f(lam + 0.5 * h * l2, l3, t3);
        f(lam + h * l3, l4, t4);
        lam += h / 6.0 * (l1 + 2 * l2 + 2 * l3 + l4);
        T += h / 6.0 * (t1 + 2 * t2 + 2 * t3 + t4);
    }
    return {lam, T};
}
} // namespace

TEST_CASE("branch closed forms match a numerical integration of Eq. 11 and d dT/dt = q / c_v(lambda)",
          "[kinetics][branch_solution]") {
    const double tau = 9 * ns, q = 4.0e10;  // q: ~100 K per tau on alpha
    for (const bool second : {false, true})
        for (const bool forward : {true, false})
            for (const double lambda0 : {0.001, 0.3, 0.9})
                for (const double s_over_tau : {0.02, 1.0, 3.0}) {
                    const double s = s_over_tau * tau;
                    const auto ref = rk4(second, forward, lambda0, s, tau, q);
                    const auto got = second
                                         ? kinetics::second_order_branch_solution(lambda0, 0.0, s, tau, q, c_alpha, c_eps, forward)
                                         : kinetics::first_order_branch_solution(lambda0, 0.0, s, tau, q, c_alpha, c_eps, forward);
                    INFO("second " << second << " forward " << forward << " lambda0 " << lambda0 << " s/tau " << s_over_tau);
                    // Both are exact to round-off (~1e-16 per operation, a few hundred operations in the closed form,
                    // 20000 steps in RK4): 1e-12 relative leaves room for RK4's accumulated round-off only.
                    CHECK(got.lambda == Approx(ref.lambda).epsilon(1e-12));
                    CHECK(got.dT_irr_K == Approx(ref.dT_irr_K).epsilon(1e-12));
                }
}

TEST_CASE("branch closed forms keep full precision for steps of 1e-6 tau", "[kinetics][branch_solution]") {
    // The increments are written with expm1/log1p: at s = 1e-6 tau they equal the first-order Taylor terms
    // r(lambda0) s and q s / c_v(lambda0) to the next Taylor order (relative 1e-6 / 2 of the increment).
    const double tau = 9 * ns, s = 1e-6 * tau, q = 4.0e10, l0 = 0.4;
    const auto a = kinetics::first_order_branch_solution(l0, 0.0, s, tau, q, c_alpha, c_eps, true);
    CHECK((a.lambda - l0) == Approx((1 - l0) * s / tau).epsilon(1e-6));
    CHECK(a.dT_irr_K == Approx(q * s / (c_alpha + l0 * (c_eps - c_alpha))).epsilon(1e-6));
    const auto b = kinetics::second_order_branch_solution(l0, 0.0, s, tau, q, c_alpha, c_eps, false);
    CHECK((b.lambda - l0) == Approx(-l0 * (1 - l0) * s / tau).epsilon(1e-6));
    CHECK(b.dT_irr_K == Approx(q * s / (c_alpha + l0 * (c_eps - c_alpha))).epsilon(1e-6));
}

TEST_CASE("the engine's exact path agrees with CVODE through activation, a threshold crossing and completion",
          "[kinetics][engine][branch_solution]") {
    for (const auto order : {KineticsOrder::First, KineticsOrder::Second}) {
        const kinetics::ElementModel m(test::table1_iron(), order, 300.0);
        const std::size_t n = 40;
        std::vector<double> d(n, 9e-6);
        kinetics::KineticsSettings exact, cvode;
        cvode.exact_branch_steps = false;
        kinetics::KineticsEngine a(m, d, exact, 4), b(m, d, cvode, 4);
        std::vector<double> la(n, a.initial_lambda()), lb(n, b.initial_lambda());  // each engine's lambda (the caller's)
        // Each element: a pressure ramp from 11 to 14-22 GPa over 30 ns, held, then down to 11.5 GPa (the forward
        // branch ends at the threshold: a crossing inside a step), under a heating of 1e9-4e10 W/kg.
        const double dt = 0.15 * ns;
        const int steps = 600;
        std::vector<double> p0(n), p1(n), q(n);
        const auto pressure = [&](std::size_t i, double t) {
            const double top = (14.0 + 8.0 * static_cast<double>(i) / n) * GPa;
            if (t < 30 * ns) return 11 * GPa + (top - 11 * GPa) * t / (30 * ns);
            if (t < 50 * ns) return top;
            return std::max(11.5 * GPa, top - (top - 11.5 * GPa) * (t - 50 * ns) / (20 * ns));
        };
        for (int k = 0; k < steps; ++k) {
            for (std::size_t i = 0; i < n; ++i) {
                p0[i] = pressure(i, k * dt);
                p1[i] = pressure(i, (k + 1) * dt);
                q[i] = 1e9 + 1e9 * static_cast<double>(i);
            }
            a.advance(dt, {p0, p1, q}, la);
            b.advance(dt, {p0, p1, q}, lb);
        }
        CHECK(a.totals().exact > 0);
        CHECK(a.totals().integrated < b.totals().integrated / 10);  // CVODE only around switches
        for (std::size_t i = 0; i < n; ++i) {
            INFO("order " << static_cast<int>(order) << " element " << i);
            CHECK(a.branch()[i] == b.branch()[i]);
            // CVODE's global error over the run: each step's local error is <= rtol |y| + atol (rtol 1e-6), and
            // Eq. 11 contracts errors (d r / d lambda <= 0 near completion), so 600 steps bound it by
            // 600 (1e-6 + 1e-9) ~ 6e-4 in lambda; dT_irr (~50 K here) by 600 (1e-6 x 50 + 1e-6) ~ 3e-2 K.
            CHECK(la[i] == Approx(lb[i]).margin(6e-4));
            CHECK(a.dT_irr()[i] == Approx(b.dT_irr()[i]).margin(3e-2));
        }
    }
}
