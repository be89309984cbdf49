#pragma once
// One phase's isotherm in the Mie-Grueneisen model (mie_gruneisen.hpp) as its solvers need it: p(V, T) with dp/dV,
// dp/dT, T_r and dT_r/dV from one evaluation (one power, or one cube root and one exponential, for the cold curve and
// one exponential for T_r), and a start volume from the cold curve. Inline: the element solves
// (mie_gruneisen_element.cpp) evaluate it several times per element-step; mg_stable_volume (mie_gruneisen.cpp) too.
#include "thermo/mie_gruneisen.hpp"

#include <algorithm>
#include <cmath>

namespace shockdem::thermo::isotherm {

// The cold curve's p_c(V) and dp_c/dV (Murnaghan with one power: r = (V0/V)^K0', p = (K0/K0') (r - 1),
// dp/dV = -K0 r / V; the other forms through ColdCurve).
inline void cold_curve(const MieGruneisenParameters& m, double V, double& pc, double& dpc_dV) {
    if (m.cold.form == ColdCurveForm::Murnaghan) {
        const double r = std::pow(m.cold.V0_m3_kg / V, m.cold.K0_prime);
        pc = m.cold.K0_Pa / m.cold.K0_prime * (r - 1.0);
        dpc_dV = -m.cold.K0_Pa * r / V;
        return;
    }
    double K = 0.0;
    m.cold.pressure_and_modulus(V, pc, K);
    dpc_dV = -K / V;
}
// A start for the solves in V: the Murnaghan curve with the cold curve's K0 and K0' at p (the curve itself for a
// Murnaghan phase; within a few per cent of a Vinet or BM3 one to ~100 GPa), clamped into its domain.
inline double cold_start(const MieGruneisenParameters& m, double p) {
    const double x = std::max(1.0 + m.cold.K0_prime * p / m.cold.K0_Pa, 0.1);
    return m.cold.V0_m3_kg * std::pow(x, -1.0 / m.cold.K0_prime);
}

// One phase at (V, T): p and the derivatives.
struct PhaseEval {
    double p, dp_dV, dp_dT, Tr, dTr_dV;
};
inline PhaseEval evaluate(const MieGruneisenParameters& m, double V, double T) {
    double pc = 0.0, dpc = 0.0;
    cold_curve(m, V, pc, dpc);
    const double gv = mg_gamma_over_V(m, V);
    const double Tr = mg_isentrope_temperature(m, V);
    PhaseEval e;
    e.Tr = Tr;
    e.dTr_dV = -Tr * gv;
    e.dp_dT = gv * m.cv_J_kgK;
    e.p = pc + e.dp_dT * (T - Tr);
    // d(Gamma/V)/dV = (q - 1) (Gamma/V) / V
    e.dp_dV = dpc + m.cv_J_kgK * (gv * (m.q - 1.0) / V * (T - Tr) - gv * e.dTr_dV);
    return e;
}

} // namespace shockdem::thermo::isotherm
