#include "thermo/mie_gruneisen.hpp"

#include "core/error.hpp"
#include "thermo/mie_gruneisen_isotherm.hpp"
#include "numerics/brent_root.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <fmt/format.h>

namespace shockdem::thermo {

double mg_cold_energy(const MieGruneisenParameters& m, double V) { return m.cold.energy(V); }

double mg_pressure(const MieGruneisenParameters& m, double V, double T) {
    return m.cold.pressure(V) + mg_gamma_over_V(m, V) * m.cv_J_kgK * (T - mg_isentrope_temperature(m, V));
}

MieGruneisenState mg_state_at_volume(const MieGruneisenParameters& m, double V, double T) {
    const double Tr = mg_isentrope_temperature(m, V);
    const double Ec = mg_cold_energy(m, V);
    MieGruneisenState s;
    s.V_m3_kg = V;
    s.T_K = T;
    s.p_Pa = m.cold.pressure(V) + mg_gamma_over_V(m, V) * m.cv_J_kgK * (T - Tr);
    s.S_J_kgK = m.S0_J_kgK + m.cv_J_kgK * std::log(T / Tr);
    s.E_J_kg = m.H0_J_kg + Ec + m.cv_J_kgK * (T - Tr);
    s.F_J_kg = m.H0_J_kg + Ec - T * m.S0_J_kgK + m.cv_J_kgK * ((T - Tr) - T * std::log(T / Tr));
    return s;
}

MieGruneisenState mg_state_at_pressure(const MieGruneisenParameters& m, double p, double T) {
    const double V0 = m.cold.V0_m3_kg;
    auto f = [&](double a) { return mg_pressure(m, a * V0, T) - p; };
    // [0.3, 2] V0 first. Where it does not bracket (a soft cold curve such as Vinet's, with q = -1: at V/V0 = 0.3 the
    // isentrope is so hot that p(V, T) < p), march down from 2 V0 in steps of 3 % to the first sign change: the
    // root on the branch connected to expansion.
    double lo = 0.3, hi = 2.0;
    if (!(f(lo) * f(hi) <= 0.0) && f(hi) < 0.0) {
        lo = hi;
        while (lo > 0.3 && f(lo) < 0.0) {
            hi = lo;
            lo *= 0.97;
        }
    }
    auto a = numerics::brent_root(f, lo, hi, {0.0, 1e-15});
    if (!a) {
        // A hot isotherm with a loop above p at both ends of the bracket: its stable branch.
        const double Vs = mg_stable_volume(m, p, T).V;
        if (std::isfinite(Vs)) a = Vs / V0;
    }
    if (!a)
        throw SolverError(fmt::format("Mie-Grueneisen: no stable volume in [0.2, 3] V0 gives p = {:.6g} GPa at T = {:.6g} K "
                                      "(the isotherm's minimum lies above p: a hot phase past its spinodal)",
                                      p * 1e-9, T));
    MieGruneisenState s = mg_state_at_volume(m, *a * V0, T);
    s.p_Pa = p;  // exact by construction (the root is to 1e-15 in V/V0)
    return s;
}

MgStableVolume mg_stable_volume(const MieGruneisenParameters& m, double p, double T) {
    constexpr double kNaN = std::numeric_limits<double>::quiet_NaN(), kMarch = 1.05;
    MgStableVolume out{kNaN, kNaN};
    const double V_min = 0.2 * m.cold.V0_m3_kg, V_max = 3.0 * m.cold.V0_m3_kg;
    double V_a = std::clamp(isotherm::cold_start(m, p), V_min, V_max);
    const isotherm::PhaseEval e0 = isotherm::evaluate(m, V_a, T);
    if (!std::isfinite(e0.p) || !(e0.dp_dV < 0.0)) return out;
    if (e0.p == p) {
        out.V = V_a;
        return out;
    }
    const bool up = e0.p > p;  // p(V) falls with V on the stable branch: the root is at larger V
    for (int k = 0; k < 200; ++k) {
        const double V = up ? V_a * kMarch : V_a / kMarch;
        if (V > V_max * kMarch || V < V_min / kMarch) return out;
        const isotherm::PhaseEval ev = isotherm::evaluate(m, V, T);
        if (!std::isfinite(ev.p)) return out;
        const double lo = std::min(V_a, V), hi = std::max(V_a, V);
        if (up ? ev.p <= p : ev.p >= p) {
            out.V = numerics::brent_root_or_nan([&](double x) { return isotherm::evaluate(m, x, T).p - p; }, lo, hi, {0.0, 1e-14, 200});
            return out;
        }
        if (!(ev.dp_dV < 0.0)) {
            out.V_spinodal = numerics::brent_root_or_nan([&](double x) { return isotherm::evaluate(m, x, T).dp_dV; }, lo, hi, {0.0, 1e-14, 200});
            return out;
        }
        V_a = V;
    }
    return out;
}

MieGruneisenJump mg_hugoniot_centred(const MieGruneisenParameters& m, double Vi, double Ei, double V) {
    // Ex = E_c + (H0 - E_i): the energy above the initial state on the isentrope (from rest: H0 - E_i = 0 exactly).
    const double gv = mg_gamma_over_V(m, V), Ex = mg_cold_energy(m, V) + (m.H0_J_kg - Ei);
    const double den = 1.0 - 0.5 * gv * (Vi - V);
    if (!(den > 0.0))
        throw SolverError(fmt::format("Mie-Grueneisen Hugoniot: V/V0 = {:.4g} is beyond the limiting compression "
                                      "(Gamma/V (V_i - V)/2 = {:.4g} >= 1)",
                                      V / m.cold.V0_m3_kg, 1.0 - den));
    MieGruneisenJump j;
    j.p_Pa = (m.cold.pressure(V) - gv * Ex) / den;
    j.T_K = mg_isentrope_temperature(m, V) + (0.5 * j.p_Pa * (Vi - V) - Ex) / m.cv_J_kgK;
    return j;
}

MieGruneisenJump mg_hugoniot_from_rest(const MieGruneisenParameters& m, double a) {
    return mg_hugoniot_centred(m, m.cold.V0_m3_kg, m.H0_J_kg, a * m.cold.V0_m3_kg);
}

} // namespace shockdem::thermo
