#pragma once
// The thermally consistent option for one phase: a Mie-Grueneisen free energy built on the study's own
// ingredients (material file `[material] thermal_pressure = "mie-gruneisen"`; issue 18, item 2). SI units.
//
// The Grueneisen parameter is Gamma(V) = gamma0 (V/V0)^q (Gamma0 = gamma0 of Table 1), any finite q, with the isentrope
// through (V0, T0) T_r(V) = T0 exp[gamma0 (1 - a^q) / q], a = V / V0 (q = 0: the limit T0 a^-gamma0, Gamma = gamma0).
// Two exponents matter:
//   q = -1: what the study's Eq. 3 implies. With Murnaghan's p(V) = B0[(V0/V)^beta - 1], (p/B0 + 1)^(1/beta) = V0/V,
//           so Eq. 3 is T_r = T0 exp[gamma0 (V0/V - 1)] and Gamma = gamma0 V0/V (Gamma / rho constant): the study's
//           isentrope is kept exactly. Gamma grows with compression, so the Hugoniot has a limiting compression
//           where (Gamma/V)(V0 - V)/2 = 1: V/V0 = 0.588 (alpha, gamma0 1.68), 0.637 (eps, 2.24).
//   q = +1: rho Gamma = rho0 Gamma0 (Gamma / V constant), the common approximation; T_r = T0 exp[gamma0 (1 - V/V0)],
//           which is NOT Eq. 3 (the element temperatures would follow this isentrope instead).
// With a cold curve (cold_curve.hpp: the study's Murnaghan, or Vinet, or BM3) as the isentrope's pressure p_c(V) and
// c_v constant, the Helmholtz energy per mass
//     F(V, T) = H0 + E_c(V) - T S0 + c_v [(T - T_r(V)) - T ln(T / T_r(V))],
//     E_c(V)  = integral_V^V0 p_c dV'  (ColdCurve::energy; Murnaghan: B0 V0 [(a^(1 - beta) - 1)/(beta - 1) - (1 - a)]),
// gives every other function by differentiation:
//     p(V, T) = -dF/dV = p_c(V) + (Gamma(V) / V) c_v (T - T_r(V))       (the form)
//     S       = -dF/dT = S0 + c_v ln(T / T_r(V))
//     E = F + T S = H0 + E_c(V) + c_v (T - T_r(V)),   H = E + p V,   G(p, T) = F + p V at the V where p(V, T) = p.
// At (V0, T0): p = 0, H = H0, S = S0, as Table 1's reference state. On the isentrope (T = T_r) p = p_c. The study's
// Eqs. 9-10 are the q = -1 model with V replaced by the isentrope's V(p) and T_r linearised in H: they have no
// thermal pressure, so their Gibbs energy implies a thermal expansion the EOS lacks (phase.hpp).
#include "thermo/cold_curve.hpp"

#include <cmath>

namespace shockdem::thermo {

struct MieGruneisenParameters {
    ColdCurve cold;      // p_c(V): the isentrope through (V0, T0)
    double gamma0 = 0.0, cv_J_kgK = 0.0, H0_J_kg = 0.0, S0_J_kgK = 0.0, T0_K = 0.0;
    double q = -1.0;     // Gamma = gamma0 (V/V0)^q, any finite q: -1 the study's Eq. 3, +1 rho Gamma = const
};

struct MieGruneisenState {
    double V_m3_kg = 0.0, p_Pa = 0.0, T_K = 0.0;
    double E_J_kg = 0.0, S_J_kgK = 0.0, F_J_kg = 0.0;
    double H() const { return E_J_kg + p_Pa * V_m3_kg; }
    double G() const { return F_J_kg + p_Pa * V_m3_kg; }
};

// Gamma(V) / V = gamma0 a^q / V, a = V / V0: no power for q = -1 (gamma0 V0 / V^2, the study's Eq. 3), 0 and 1
// (rho Gamma = const: gamma0 / V0). Inline: the element solves evaluate it several times per element-step.
inline double mg_gamma_over_V(const MieGruneisenParameters& m, double V) {
    if (m.q == -1.0) return m.gamma0 * m.cold.V0_m3_kg / (V * V);
    if (m.q == 1.0) return m.gamma0 / m.cold.V0_m3_kg;
    if (m.q == 0.0) return m.gamma0 / V;
    return m.gamma0 * std::pow(V / m.cold.V0_m3_kg, m.q) / V;
}
// T_r(V) = T0 exp(gamma0 (1 - a^q) / q), the isentrope through (V0, T0): q = -1 in the study's Eq. 3 arithmetic
// (gamma0 (V0/V - 1)), q = 1 as gamma0 (1 - a) (one exponential), q = 0 as the limit T0 a^-gamma0, any other q with
// (1 - a^q)/q = -expm1(q ln a)/q (accurate for small |q|).
inline double mg_isentrope_temperature(const MieGruneisenParameters& m, double V) {
    if (m.q == -1.0) return m.T0_K * std::exp(m.gamma0 * (m.cold.V0_m3_kg / V - 1.0));
    const double a = V / m.cold.V0_m3_kg;
    if (m.q == 1.0) return m.T0_K * std::exp(m.gamma0 * (1.0 - a));
    const double la = std::log(a);
    const double g = m.q == 0.0 ? -la : -std::expm1(m.q * la) / m.q;
    return m.T0_K * std::exp(m.gamma0 * g);
}
double mg_cold_energy(const MieGruneisenParameters& m, double V_m3_kg);            // E_c(V)
double mg_pressure(const MieGruneisenParameters& m, double V_m3_kg, double T_K);   // p(V, T)
MieGruneisenState mg_state_at_volume(const MieGruneisenParameters& m, double V_m3_kg, double T_K);
// The volume at (p, T) on the stable branch (dp/dV < 0) of the isotherm. A thermal pressure that does not fall with
// expansion (q = 1: rho Gamma = const) lifts the isotherm's minimum (the spinodal, dp/dV = 0 at fixed T, which the Vinet
// curve has and Murnaghan's reaches only at infinite volume), so a hot isotherm p(V) has a loop and no stable state
// below its minimum. From the cold curve's volume at p, a march in V (a factor 1.05 a step: up where the thermal
// pressure is positive there, down where it is negative) until p is crossed (then GSL Brent in that interval: one
// crossing, dp/dV < 0 up to it) or dp/dV turns non-negative first (V = NaN; V_spinodal: that extremum by Brent on dp/dV).
// Inside 0.2 .. 3 V0.
struct MgStableVolume {
    double V = 0.0;           // [m^3/kg]; NaN: no stable state at (p, T)
    double V_spinodal = 0.0;  // NaN unless V is: the isotherm's extremum that bounds the stable branch
};
MgStableVolume mg_stable_volume(const MieGruneisenParameters& m, double p_Pa, double T_K);
// The state at (p, T): V from p(V, T) = p (GSL Brent on V/V0 in [0.3, 2], or below the first sign change marching down
// from 2 where that does not bracket; where neither brackets, the stable branch of mg_stable_volume); SolverError if the
// phase has no stable state at (p, T).
MieGruneisenState mg_state_at_pressure(const MieGruneisenParameters& m, double p_Pa, double T_K);

// The Rankine-Hugoniot state from rest (V0, T0, p = 0) at V = a V0: E - H0 = p (V0 - V) / 2 with E(V, p) from the
// free energy gives p [1 - (Gamma/V)(V0 - V)/2] = p_c - (Gamma/V) E_c in closed form, and T from
// c_v (T - T_r) = p (V0 - V)/2 - E_c. SolverError beyond the limiting compression (the bracket <= 0).
struct MieGruneisenJump {
    double p_Pa = 0.0, T_K = 0.0;
};
MieGruneisenJump mg_hugoniot_from_rest(const MieGruneisenParameters& m, double v_over_v0);
// The same jump from another rest state (V_i, p = 0, specific energy E_i), e.g. the alpha phase at rest for an epsilon
// final state (E_i = H0 of alpha): E - E_i = p (V_i - V)/2 gives p [1 - (Gamma/V)(V_i - V)/2] = p_c - (Gamma/V)(E_c + H0 -
// E_i). mg_hugoniot_from_rest(m, a) is this with V_i = V0, E_i = H0, V = a V0. SolverError where the bracket is <= 0.
MieGruneisenJump mg_hugoniot_centred(const MieGruneisenParameters& m, double V_initial_m3_kg, double E_initial_J_kg,
                                     double V_m3_kg);

} // namespace shockdem::thermo
