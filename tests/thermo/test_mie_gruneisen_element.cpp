// An element's state in the Mie-Grueneisen model (thermo/mie_gruneisen_element.hpp): each solve is checked against the
// equations that define it (residuals formed here from mie_gruneisen.hpp's closed forms, not from the solver), the
// pure phases against closed forms, and the energy equation c_v d(dT) = -p_th dV against the entropy.
#include "core/error.hpp"
#include "iron_data.hpp"
#include "thermo/mie_gruneisen_element.hpp"
#include "thermo/phase.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <limits>

using namespace shockdem;

namespace {
thermo::MieGruneisenParameters mg_of(const thermo::PhaseData& d) {
    return thermo::Phase(d, 300.0, {thermo::ThermalModel::MieGruneisen, -1.0}).mie_gruneisen();
}
const thermo::MieGruneisenParameters& alpha() {
    static const auto m = mg_of(test::alpha_data());
    return m;
}
const thermo::MieGruneisenParameters& epsilon() {
    static const auto m = mg_of(test::epsilon_data());
    return m;
}
// The thermal temperature of a mixed state by its definition: c_mix dT = sum w c (T - T_r(V_k)).
double thermal_dT(double lambda, const thermo::MgElementState& s) {
    const double c0 = (1 - lambda) * alpha().cv_J_kgK, c1 = lambda * epsilon().cv_J_kgK;
    return (c0 * (s.T_K - thermo::mg_isentrope_temperature(alpha(), s.V_parent)) +
            c1 * (s.T_K - thermo::mg_isentrope_temperature(epsilon(), s.V_product))) / (c0 + c1);
}
}  // namespace

TEST_CASE("MG element: a pure phase at (V, dT) is the closed form, and (p, dT) inverts it", "[thermo][mie_gruneisen]") {
    const auto& a = alpha();
    for (double r : {1.0, 0.9, 0.75}) {
        for (double dT : {0.0, 150.0, 1200.0}) {
            const double V = r * a.cold.V0_m3_kg;
            const auto s = thermo::mg_element_at_volume(a, epsilon(), V, 0.0, dT, 0.0);
            REQUIRE(s.converged);
            // p = p_c + (Gamma/V) c_v dT, T = T_r + dT: mg_pressure at T_r + dT is the same function written once.
            CHECK(s.T_K == Approx(thermo::mg_isentrope_temperature(a, V) + dT).epsilon(1e-15));
            CHECK(s.p_Pa == Approx(thermo::mg_pressure(a, V, s.T_K)).epsilon(1e-13).margin(1e-3));
            // The inverse (a Newton solve in V): back to the same V to 1e-13 (the stopping rule is 1e-14 V0).
            const auto b = thermo::mg_element_at_pressure(a, epsilon(), s.p_Pa, 0.0, dT);
            REQUIRE(b.converged);
            CHECK(b.V_parent == Approx(V).epsilon(1e-12));
            CHECK(b.T_K == Approx(s.T_K).epsilon(1e-12));
        }
    }
}

TEST_CASE("MG element: at dT = 0 a pure phase is on the study's isentrope (Eq. 3)", "[thermo][mie_gruneisen]") {
    // q = -1 with the Murnaghan curve: T_r(V(p)) = T0 exp{gamma0 [(p/B0 + 1)^(1/beta) - 1]} (Eq. 3 in p, closed form).
    for (const auto* m : {&alpha(), &epsilon()}) {
        for (double p : {0.0, 5e9, 13e9, 40e9}) {
            const auto s = thermo::mg_element_at_pressure(alpha(), epsilon(), p, m == &alpha() ? 0.0 : 1.0, 0.0);
            REQUIRE(s.converged);
            const double B0 = m->cold.K0_Pa / m->cold.K0_prime, beta = m->cold.K0_prime;
            const double eq3 = 300.0 * std::exp(m->gamma0 * (std::pow(p / B0 + 1.0, 1.0 / beta) - 1.0));
            CHECK(s.T_K == Approx(eq3).epsilon(1e-12));
        }
    }
}

TEST_CASE("MG element: a mixed element satisfies its defining equations", "[thermo][mie_gruneisen]") {
    for (double lambda : {0.1, 0.5, 0.9}) {
        for (double r : {0.95, 0.85, 0.75}) {
            for (double dT : {0.0, 300.0, 1500.0}) {
                const double V = r * alpha().cold.V0_m3_kg;
                const auto s = thermo::mg_element_at_volume(alpha(), epsilon(), V, lambda, dT, 0.0);
                INFO("lambda " << lambda << " V/V0a " << r << " dT " << dT);
                REQUIRE(s.converged);
                // Residuals of the definition: volumes add up, both phases at p and T, the thermal energy is c_mix dT.
                // Newton stops at a p step of 1e-7 K0 (quadratic: error ~1e-14 K0, ~2e-3 Pa); 1e-9 relative on V
                // and 10 Pa on p leave room for the phases' own stopping rules (1e-14 V0).
                CHECK((1 - lambda) * s.V_parent + lambda * s.V_product == Approx(V).epsilon(1e-12));
                CHECK(thermo::mg_pressure(alpha(), s.V_parent, s.T_K) == Approx(s.p_Pa).margin(10.0));
                CHECK(thermo::mg_pressure(epsilon(), s.V_product, s.T_K) == Approx(s.p_Pa).margin(10.0));
                CHECK(thermal_dT(lambda, s) == Approx(dT).margin(1e-8));
                // And the pressure-driven solve (the kinetics' direction) gives the same temperature.
                const auto b = thermo::mg_element_at_pressure(alpha(), epsilon(), s.p_Pa, lambda, dT);
                REQUIRE(b.converged);
                CHECK(b.T_K == Approx(s.T_K).epsilon(1e-11));
            }
        }
    }
}

TEST_CASE("MG element: the energy equation c_v d(dT) = -p_th dV is the adiabat", "[thermo][mie_gruneisen]") {
    // An adiabatic, reversible compression keeps S = S0 + c_v ln(T / T_r(V)). Step dT by -p_th dV / c_v and the
    // entropy must be unchanged to second order in dV: halving dV quarters the change.
    const auto& a = alpha();
    const double V = 0.85 * a.cold.V0_m3_kg, dT = 800.0;
    const auto S = [&](double v, double d) { return a.S0_J_kgK + a.cv_J_kgK * std::log((thermo::mg_isentrope_temperature(a, v) + d) / thermo::mg_isentrope_temperature(a, v)); };
    double prev = 0.0;
    for (double h : {1e-3, 5e-4}) {
        const double dV = -h * V;
        const double dT1 = dT - thermo::mg_thermal_pressure(a, V, dT) * dV / a.cv_J_kgK;
        const double change = std::abs(S(V + dV, dT1) - S(V, dT));
        // A first-order error would be ~ c_v Gamma (dT / T) h ~ 0.5 c_v h; what is left is O(h^2) (~2.6 c_v h^2).
        CHECK(change < 0.01 * a.cv_J_kgK * h);
        if (prev > 0.0) CHECK(change / prev == Approx(0.25).margin(0.02));
        prev = change;
    }
}

TEST_CASE("MG element: G, H, S at (p, T) agree with the Phase's own solve", "[thermo][mie_gruneisen]") {
    // Phase::gibbs with the MG model solves V(p, T) by Brent (mie_gruneisen.cpp); mg_gibbs by Newton: two solvers.
    const thermo::Phase ph(test::epsilon_data(), 300.0, {thermo::ThermalModel::MieGruneisen, -1.0});
    for (double p : {0.0, 12e9, 60e9}) {
        for (double T : {300.0, 900.0}) {
            CHECK(thermo::mg_gibbs(ph.mie_gruneisen(), p, T) == Approx(ph.gibbs(p, T)).epsilon(1e-12));
            CHECK(thermo::mg_enthalpy(ph.mie_gruneisen(), p, T) == Approx(ph.enthalpy(p, T)).epsilon(1e-12));
            CHECK(thermo::mg_entropy(ph.mie_gruneisen(), p, T) == Approx(ph.entropy(p, T)).epsilon(1e-12));
        }
    }
}

namespace {
// The modern iron's epsilon (materials/iron_modern.toml: Dewaele 2006's Vinet, Table 1's gamma0 and c_v) with
// rho Gamma = const (q = 1): its thermal pressure does not fall with expansion, so a hot isotherm has a minimum (the
// Vinet spinodal, -21.3 GPa cold, lifted by the thermal pressure) and a Newton from the cold volume can step past it.
thermo::MieGruneisenParameters hot_epsilon() {
    thermo::MieGruneisenParameters m;
    m.cold = thermo::ColdCurve::vinet(8269.378, 163.4e9, 5.38);
    m.gamma0 = 2.24;
    m.cv_J_kgK = 446.0;
    m.H0_J_kg = 161.007e3;
    m.S0_J_kgK = 539.0;
    m.T0_K = 300.0;
    m.q = 1.0;
    return m;
}
// The isotherm p(V, T) on a fine grid (0.2 .. 3 V0, 1e5 points; mg_pressure, the closed form): the first crossing of
// p from the compressed side while p(V) still falls, and the isotherm's first minimum. An independent reference for
// the stable-branch search (no Newton, no Brent, no march).
struct IsothermScan {
    double V_root = std::numeric_limits<double>::quiet_NaN(), V_min = std::numeric_limits<double>::quiet_NaN();
};
IsothermScan scan(const thermo::MieGruneisenParameters& m, double p, double T) {
    IsothermScan s;
    const int n = 100000;
    double V_prev = 0.2 * m.cold.V0_m3_kg, p_prev = thermo::mg_pressure(m, V_prev, T);
    for (int k = 1; k <= n; ++k) {
        const double V = m.cold.V0_m3_kg * (0.2 + 2.8 * k / n), pv = thermo::mg_pressure(m, V, T);
        if (pv >= p_prev) {  // the minimum: the stable branch ends here
            s.V_min = V_prev;
            return s;
        }
        if (p_prev > p && pv <= p) {
            s.V_root = V_prev + (V - V_prev) * (p_prev - p) / (p_prev - pv);
            return s;
        }
        V_prev = V;
        p_prev = pv;
    }
    return s;
}
}  // namespace

TEST_CASE("MG element: a hot phase's volume at (p, T) is on the stable branch of its isotherm, or absent past its spinodal",
          "[thermo][mie_gruneisen]") {
    // At 22.86 GPa (a seam element of the modern deck at 5.2 km/s): the isotherm's minimum (at V/V0 = 1.38) is
    // 2.4 / 19.0 / 43.8 / 76.8 GPa at 3000 / 5000 / 8000 / 12000 K, so the phase exists up to 5000 K and not at
    // 8000 or 12000 K (no stable state). Grid step 2.8e-5 V0: the reference root is good to ~1e-9 V0
    // (linear interpolation of a smooth curve), the minimum to one grid step.
    const auto m = hot_epsilon();
    const double p = 22.8553e9;
    for (double T : {300.0, 3000.0, 5000.0, 8000.0, 12000.0}) {
        const auto ref = scan(m, p, T);
        const auto pt = thermo::mg_phase_at(m, p, T);
        INFO("T = " << T << " K");
        if (std::isfinite(ref.V_root)) {
            REQUIRE(pt.ok());
            CHECK(pt.V_m3_kg == Approx(ref.V_root).epsilon(1e-8));
            CHECK(thermo::mg_pressure(m, pt.V_m3_kg, T) == Approx(p).epsilon(1e-10));  // its defining equation
            CHECK(pt.dp_dV < 0.0);
        } else {
            REQUIRE(std::isfinite(ref.V_min));
            CHECK_FALSE(pt.ok());
            // G continued from the spinodal: F(V_s, T) + p V_s. The scan's minimum is one grid step from V_s, where G
            // is stationary to first order in V only at p = p_s; here dG/dV = p - p(V, T) ~ (p - p_s): the grid's
            // error in G is ~ |p - p_s| * 2.8e-5 V0 ~ 1e-4 of |G|.
            const double Gs = thermo::mg_gibbs_at(m, ref.V_min, T, p);
            CHECK(thermo::mg_gibbs_continued(m, p, T) == Approx(Gs).epsilon(1e-4));
        }
    }
    CHECK(std::isfinite(scan(m, p, 5000.0).V_root));  // the cases above include both kinds
    CHECK(std::isnan(scan(m, p, 8000.0).V_root));
}

TEST_CASE("MG phase: the state at (p, T) of a hot isotherm with a loop is on its stable branch, or refused",
          "[thermo][mie_gruneisen]") {
    // mg_state_at_pressure (thermo point, the boundary searches) brackets in [0.3, 2] V0; at 5000 K both ends lie
    // above 22.86 GPa (the loop), so it takes the stable branch; at 8000 K the phase has no stable state: SolverError.
    const auto m = hot_epsilon();
    const double p = 22.8553e9;
    const auto ref = scan(m, p, 5000.0);
    REQUIRE(std::isfinite(ref.V_root));
    const auto st = thermo::mg_state_at_pressure(m, p, 5000.0);
    CHECK(st.V_m3_kg == Approx(ref.V_root).epsilon(1e-8));
    CHECK(thermo::mg_pressure(m, st.V_m3_kg, 5000.0) == Approx(p).epsilon(1e-10));
    CHECK(st.V_m3_kg == Approx(thermo::mg_phase_at(m, p, 5000.0).V_m3_kg).epsilon(1e-12));
    CHECK_THROWS_AS(thermo::mg_state_at_pressure(m, p, 8000.0), SolverError);
}

TEST_CASE("MG element: G continued past the spinodal joins G(p) with its slope at the end of the curve",
          "[thermo][mie_gruneisen]") {
    // At T = 5000 K: the isotherm's minimum p_s = 19.0 GPa (from the scan); just above it G is the phase's, just below the
    // continuation: the two agree to O(dp) and dG/dp = V on both sides (C1).
    const auto m = hot_epsilon();
    const double T = 5000.0;
    double p_s = 1e30;
    for (int k = 0; k <= 100000; ++k) p_s = std::min(p_s, thermo::mg_pressure(m, m.cold.V0_m3_kg * (0.2 + 2.8e-5 * k), T));
    const double dp = 1e-4 * std::abs(p_s);
    const double G_above = thermo::mg_gibbs_continued(m, p_s + dp, T), G_below = thermo::mg_gibbs_continued(m, p_s - dp, T);
    REQUIRE(thermo::mg_phase_at(m, p_s + dp, T).ok());
    REQUIRE_FALSE(thermo::mg_phase_at(m, p_s - dp, T).ok());
    const double V_s = thermo::mg_phase_at(m, p_s + dp, T).V_m3_kg;  // near the spinodal
    // (G(p_s + dp) - G(p_s - dp)) / 2dp = V_s to O(sqrt(dp)) (G's curvature -dV/dp diverges at the spinodal as
    // (p - p_s)^(-1/2)): 1 % of V.
    CHECK((G_above - G_below) / (2 * dp) == Approx(V_s).epsilon(1e-2));
}

TEST_CASE("MG element: at (p, lambda = 1, dT) with the absent parent past its spinodal the element still has its T",
          "[thermo][mie_gruneisen]") {
    // A pure epsilon element at 22.86 GPa and dT = 3000 K: T = T_r(V_e) + dT with p_e(V_e, T) = p (its defining
    // equations); the parent (alpha of Table 1, Murnaghan, q = 1 here) may be absent: V_parent NaN, not a failure.
    const auto e = hot_epsilon();
    auto a = alpha();
    a.q = 1.0;
    for (double dT : {0.0, 1000.0, 3000.0}) {
        const auto s = thermo::mg_element_at_pressure(a, e, 22.8553e9, 1.0, dT);
        INFO("dT = " << dT);
        REQUIRE(s.converged);
        CHECK(thermo::mg_pressure(e, s.V_product, s.T_K) == Approx(22.8553e9).epsilon(1e-9));
        CHECK(s.T_K - thermo::mg_isentrope_temperature(e, s.V_product) == Approx(dT).margin(1e-6 * (dT + 300)));
        if (std::isfinite(s.V_parent)) CHECK(thermo::mg_pressure(a, s.V_parent, s.T_K) == Approx(22.8553e9).epsilon(1e-9));
    }
}

TEST_CASE("MG element: a mixed element at (V, lambda, dT) near a phase's spinodal satisfies its defining equations",
          "[thermo][mie_gruneisen]") {
    // The states the Newton misses (a hot mixed element expanded toward the epsilon spinodal): the bracketed solve's
    // result must meet w0 V_a + w1 V_e = V, p_a = p_e = p at one T, and the energy row; or be absent where V lies
    // beyond every volume the mixture reaches (then the scan of the mixture's largest volume says so).
    const auto e = hot_epsilon();
    auto a = alpha();
    a.q = 1.0;
    // (lambda 0.6, J 1.25, dT 1000 K from p_guess 0: the Newton fails there and Brent on p finds p = -12.69 GPa.)
    struct Case { double lambda, J, dT, p_guess; };
    for (const Case c : {Case{0.27, 1.05, 500.0, -8.8e9}, Case{0.27, 1.05, 1394.5, -8.8e9}, Case{0.27, 1.15, 500.0, -8.8e9},
                         Case{0.27, 1.19, 1394.5, -8.8e9}, Case{0.6, 1.25, 1000.0, 0.0}}) {
        {
            const double lambda = c.lambda, J = c.J, dT = c.dT, V = J * a.cold.V0_m3_kg;
            const auto s = thermo::mg_element_at_volume(a, e, V, lambda, dT, c.p_guess);
            INFO("lambda = " << lambda << ", J = " << J << ", dT = " << dT);
            if (J < 1.1 || lambda == 0.6) REQUIRE(s.converged);  // inside the mixture's reach
            if (!s.converged) continue;
            CHECK((1 - lambda) * s.V_parent + lambda * s.V_product == Approx(V).epsilon(1e-10));
            CHECK(thermo::mg_pressure(a, s.V_parent, s.T_K) == Approx(s.p_Pa).margin(1e-6 * 1e9));
            CHECK(thermo::mg_pressure(e, s.V_product, s.T_K) == Approx(s.p_Pa).margin(1e-6 * 1e9));
            const double c0 = (1 - lambda) * a.cv_J_kgK, c1 = lambda * e.cv_J_kgK;
            const double dT_s = (c0 * (s.T_K - thermo::mg_isentrope_temperature(a, s.V_parent)) +
                                 c1 * (s.T_K - thermo::mg_isentrope_temperature(e, s.V_product))) / (c0 + c1);
            CHECK(dT_s == Approx(dT).epsilon(1e-8));
        }
    }
}
