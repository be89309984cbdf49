// The Mie-Grueneisen free energy (thermo/mie_gruneisen.hpp): its functions are the derivatives of F it claims
// (finite differences of F, step 1e-6 relative: truncation ~1e-12, round-off ~1e-10 of F ~ 1e6 J/kg, so 1e-6
// relative on p and S), Table 1's reference state, the isentrope, and the Phase dispatch.
#include "core/error.hpp"
#include "iron_data.hpp"
#include "thermo/mie_gruneisen.hpp"
#include "thermo/phase.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace shockdem;

namespace {
thermo::MieGruneisenParameters alpha_mg(double q = -1.0) {
    thermo::Phase ph(test::alpha_data(), 300.0, {thermo::ThermalModel::MieGruneisen, q});
    return ph.mie_gruneisen();
}
}  // namespace

TEST_CASE("Mie-Grueneisen: p = -dF/dV, S = -dF/dT, E = F + T S", "[thermo][mie_gruneisen]") {
    for (double q : {-1.0, 1.0}) {
        const auto m = alpha_mg(q);
        for (double a : {1.0, 0.9, 0.8}) {
            for (double T : {300.0, 800.0, 2500.0}) {
                const double V = a * m.cold.V0_m3_kg, hV = 1e-6 * V, hT = 1e-6 * T;
                const auto s = thermo::mg_state_at_volume(m, V, T);
                const double dFdV = (thermo::mg_state_at_volume(m, V + hV, T).F_J_kg - thermo::mg_state_at_volume(m, V - hV, T).F_J_kg) / (2 * hV);
                const double dFdT = (thermo::mg_state_at_volume(m, V, T + hT).F_J_kg - thermo::mg_state_at_volume(m, V, T - hT).F_J_kg) / (2 * hT);
                INFO("q " << q << " V/V0 " << a << " T " << T);
                CHECK(s.p_Pa == Approx(-dFdV).epsilon(1e-6).margin(1e3));
                CHECK(s.S_J_kgK == Approx(-dFdT).epsilon(1e-6));
                CHECK(s.E_J_kg == Approx(s.F_J_kg + T * s.S_J_kgK).epsilon(1e-12));
            }
        }
    }
}

TEST_CASE("Mie-Grueneisen: Table 1's reference state, the isentrope, V(p, T) and dG/dp = V", "[thermo][mie_gruneisen]") {
    const auto m = alpha_mg();
    const auto ref = thermo::mg_state_at_volume(m, m.cold.V0_m3_kg, 300.0);
    CHECK(std::abs(ref.p_Pa) < 1e-6);
    CHECK(ref.H() == Approx(m.H0_J_kg).epsilon(1e-14));
    CHECK(ref.S_J_kgK == Approx(m.S0_J_kgK).epsilon(1e-14));
    // On the isentrope the pressure is the study's Murnaghan curve and T_r is Eq. 3 (q = -1).
    for (double a : {0.95, 0.85}) {
        const double V = a * m.cold.V0_m3_kg;
        const double Tr = thermo::mg_isentrope_temperature(m, V);
        CHECK(thermo::mg_pressure(m, V, Tr) == Approx(m.cold.pressure(V)).epsilon(1e-14));
        CHECK(Tr == Approx(300.0 * std::exp(1.68 * (1.0 / a - 1.0))).epsilon(1e-14));
    }
    // q = +1: T_r = T0 exp(gamma0 (1 - V/V0)).
    const auto m1 = alpha_mg(1.0);
    CHECK(thermo::mg_isentrope_temperature(m1, 0.9 * m1.cold.V0_m3_kg) == Approx(300.0 * std::exp(1.68 * 0.1)).epsilon(1e-14));
    // Phase: G(p, T) by its volume; dG/dp = V(p, T) (central difference over 1 MPa: ~1e-9 relative).
    const thermo::Phase ph(test::alpha_data(), 300.0, {thermo::ThermalModel::MieGruneisen, -1.0});
    const double p = 20e9, T = 700.0, dp = 1e6;
    const double dGdp = (ph.gibbs(p + dp, T) - ph.gibbs(p - dp, T)) / (2 * dp);
    CHECK(dGdp == Approx(ph.gibbs_volume(p, T)).epsilon(1e-8));
    // Hotter than the isentrope at the same p: larger volume (thermal pressure).
    CHECK(ph.gibbs_volume(p, T) > ph.volume(p));
    // A jump beyond the limiting compression (q = -1, alpha: V/V0 = 0.588) is refused.
    CHECK_THROWS_AS(thermo::mg_hugoniot_from_rest(m, 0.58), SolverError);
    CHECK_NOTHROW(thermo::mg_hugoniot_from_rest(m, 0.6));
}
