#include "thermo/mie_gruneisen_element.hpp"

#include "thermo/mie_gruneisen_isotherm.hpp"

#include "numerics/brent_root.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

namespace shockdem::thermo {
namespace {

using isotherm::cold_start;
using isotherm::evaluate;
using isotherm::PhaseEval;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxIterations = 40;

// A safeguarded Newton update of V: at most a factor 1.3 per step, inside 0.2 .. 3 V0.
double guarded(const MieGruneisenParameters& m, double V, double Vn) {
    Vn = std::clamp(Vn, V / 1.3, V * 1.3);
    return std::clamp(Vn, 0.2 * m.cold.V0_m3_kg, 3.0 * m.cold.V0_m3_kg);
}

MgPhasePoint point_of(double V, const PhaseEval& e) { return {V, e.dp_dV, e.dp_dT, e.Tr, e.dTr_dV}; }

// Newton in V converges quadratically: once a step is below 1e-10 V0 the error left is ~ step^2 |f''/f'| / 2 ~ 1e-20 V0,
// far below round-off; the step is applied and the loop ends (no confirming step).
constexpr double kStepTol = 1.0e-10;

// One Newton step on (V_a, V_e, T) with the volume safeguard; true when it moved every unknown by less than its
// tolerance (the error left is then far below round-off). The caller checks T > 0.
bool apply_step(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double& Va, double& Ve, double& T,
                double dVa, double dVe, double dT) {
    const double Va_n = guarded(a, Va, Va + dVa), Ve_n = guarded(e, Ve, Ve + dVe);
    const bool done = std::abs(Va_n - Va) <= kStepTol * a.cold.V0_m3_kg && std::abs(Ve_n - Ve) <= kStepTol * e.cold.V0_m3_kg &&
                      std::abs(dT) <= 1e-10 * T;
    Va = Va_n;
    Ve = Ve_n;
    T += dT;
    return done;
}

// The bracketed solves behind the Newton ones, for the states where those fail: a hot phase near its spinodal
// (mg_stable_volume, mie_gruneisen.hpp). Slow and only reached where the Newton fails, so the Newton's results keep
// their bits.
double brent_or_nan(const std::function<double(double)>& f, double lo, double hi) {
    return numerics::brent_root_or_nan(f, lo, hi, {0.0, 1e-14, 200});
}

// The element at (p, lambda, dT) by Brent on T: the energy row
//   R(T) = c0 (T - T_ra(V_a(p, T))) + c1 (T - T_re(V_e(p, T))) - (c0 + c1) dT
// with each present phase's volume on its stable branch. R rises with T (T_r falls as the volume grows with T at
// fixed p), so one root; R(T) < 0 at T = dT. A phase of zero weight that has no stable state keeps V = NaN (it does
// not exist at (p, T): ElementModel continues its Gibbs energy, mg_gibbs_continued).
MgElementState solve_at_pressure_bracketed(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double p,
                                           double lambda, double dT) {
    const double c0 = (1.0 - lambda) * a.cv_J_kgK, c1 = lambda * e.cv_J_kgK, cmix = c0 + c1;
    const auto R = [&](double T) {
        double r = -cmix * dT;
        if (c0 > 0.0) {
            const double Va = mg_stable_volume(a, p, T).V;
            if (!std::isfinite(Va)) return kNaN;
            r += c0 * (T - mg_isentrope_temperature(a, Va));
        }
        if (c1 > 0.0) {
            const double Ve = mg_stable_volume(e, p, T).V;
            if (!std::isfinite(Ve)) return kNaN;
            r += c1 * (T - mg_isentrope_temperature(e, Ve));
        }
        return r;
    };
    double T_lo = std::max(dT, 1.0);
    double R_lo = R(T_lo);
    if (!(R_lo < 0.0)) return {};
    // Double T until R > 0; where a present phase stops existing first (R = NaN), bisect toward that edge.
    double T_hi = 2.0 * T_lo, T_nan = kNaN;
    for (int k = 0; k < 80; ++k) {
        const double r = R(T_hi);
        if (r > 0.0) break;
        if (std::isnan(r)) {
            T_nan = T_hi;
            T_hi = 0.5 * (T_lo + T_nan);
        } else {
            T_lo = T_hi;
            T_hi = std::isnan(T_nan) ? 2.0 * T_hi : 0.5 * (T_hi + T_nan);
        }
        if (T_hi > 1e6 || k == 79) return {};
    }
    const double T = brent_or_nan(R, T_lo, T_hi);
    if (!std::isfinite(T)) return {};
    return {p, T, mg_stable_volume(a, p, T).V, mg_stable_volume(e, p, T).V, 0, true};
}

// The element at (p, lambda, dT): a 3 x 3 Newton in (V_a, V_e, T) on
//   p_a(V_a, T) = p,   p_e(V_e, T) = p,   c0 (T - T_ra(V_a)) + c1 (T - T_re(V_e)) = (c0 + c1) dT,
// c_k = w_k c_vk (a pure phase: the other's weight is 0, its volume still solved at (p, T) for dG).
MgElementState solve_at_pressure(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double p,
                                 double lambda, double dT) {
    const double c0 = (1.0 - lambda) * a.cv_J_kgK, c1 = lambda * e.cv_J_kgK, cmix = c0 + c1;
    double Va = cold_start(a, p), Ve = cold_start(e, p);
    // Start: T from the cold volumes' isentropes, then one thermal correction of each volume.
    double T = dT + (c0 * mg_isentrope_temperature(a, Va) + c1 * mg_isentrope_temperature(e, Ve)) / cmix;
    for (int it = 1; it <= kMaxIterations; ++it) {
        const PhaseEval ea = evaluate(a, Va, T), ee = evaluate(e, Ve, T);
        const double ra = ea.p - p, re = ee.p - p;
        const double rT = c0 * (T - ea.Tr) + c1 * (T - ee.Tr) - cmix * dT;
        if (!(ea.dp_dV < 0.0) || !(ee.dp_dV < 0.0) || !std::isfinite(ra + re + rT)) return {};
        // Eliminate dV_k = -(r_k + dp_dT_k dT) / dp_dV_k into the energy row.
        const double ka = -ea.dp_dT / ea.dp_dV, ke = -ee.dp_dT / ee.dp_dV;  // dV/dT at fixed p
        const double ja = -ra / ea.dp_dV, je = -re / ee.dp_dV;
        const double dg = cmix - c0 * ea.dTr_dV * ka - c1 * ee.dTr_dV * ke;
        const double dTs = -(rT - c0 * ea.dTr_dV * ja - c1 * ee.dTr_dV * je) / dg;
        const bool done = apply_step(a, e, Va, Ve, T, ja + ka * dTs, je + ke * dTs, dTs);
        if (!(T > 0.0)) return {};
        if (done) return {p, T, Va, Ve, it, true};
    }
    return {};
}

} // namespace

namespace {
// mg_phase_at; where the phase has no stable state, *V_spinodal (if given) gets the bracketed search's spinodal volume,
// so that mg_gibbs_continued does not march the isotherm a second time.
MgPhasePoint phase_at(const MieGruneisenParameters& m, double p, double T, double* V_spinodal) {
    double V = cold_start(m, p);
    for (int it = 0; it < kMaxIterations; ++it) {
        const PhaseEval ev = evaluate(m, V, T);
        if (!(ev.dp_dV < 0.0) || !std::isfinite(ev.p)) break;
        const double Vn = guarded(m, V, V - (ev.p - p) / ev.dp_dV);
        const double step = Vn - V;
        V = Vn;
        if (std::abs(step) <= kStepTol * m.cold.V0_m3_kg) return point_of(V, evaluate(m, V, T));
    }
    const MgStableVolume b = mg_stable_volume(m, p, T);  // the bracketed solve (a hot isotherm with a loop)
    if (std::isfinite(b.V)) return point_of(b.V, evaluate(m, b.V, T));
    if (V_spinodal) *V_spinodal = b.V_spinodal;
    MgPhasePoint fail;
    fail.V_m3_kg = kNaN;
    return fail;
}
} // namespace

MgPhasePoint mg_phase_at(const MieGruneisenParameters& m, double p, double T) { return phase_at(m, p, T, nullptr); }
double mg_thermal_pressure(const MieGruneisenParameters& m, double V, double dT) {
    return mg_gamma_over_V(m, V) * m.cv_J_kgK * dT;
}

double mg_gibbs_at(const MieGruneisenParameters& m, double V, double T, double p) {
    return mg_state_at_volume(m, V, T).F_J_kg + p * V;
}

double mg_gibbs(const MieGruneisenParameters& m, double p, double T) {
    const MgPhasePoint pt = mg_phase_at(m, p, T);
    if (!pt.ok()) return kNaN;
    return mg_gibbs_at(m, pt.V_m3_kg, T, p);
}

double mg_enthalpy_at(const MieGruneisenParameters& m, double V, double T, double p) {
    return mg_state_at_volume(m, V, T).E_J_kg + p * V;
}

double mg_enthalpy(const MieGruneisenParameters& m, double p, double T) {
    const MgPhasePoint pt = mg_phase_at(m, p, T);
    if (!pt.ok()) return kNaN;
    return mg_enthalpy_at(m, pt.V_m3_kg, T, p);
}

double mg_entropy(const MieGruneisenParameters& m, double p, double T) {
    const MgPhasePoint pt = mg_phase_at(m, p, T);
    if (!pt.ok()) return kNaN;
    return m.S0_J_kgK + m.cv_J_kgK * std::log(T / pt.T_r_K);
}

MgElementState mg_element_at_pressure(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double p,
                                      double lambda, double dT) {
    if (!(lambda >= 0.0 && lambda <= 1.0)) return {};
    const MgElementState s = solve_at_pressure(a, e, p, lambda, dT);
    return s.converged ? s : solve_at_pressure_bracketed(a, e, p, lambda, dT);
}

double mg_gibbs_continued(const MieGruneisenParameters& m, double p, double T) {
    double Vs = kNaN;
    const MgPhasePoint pt = phase_at(m, p, T, &Vs);
    if (pt.ok()) return mg_gibbs_at(m, pt.V_m3_kg, T, p);
    return std::isfinite(Vs) ? mg_gibbs_at(m, Vs, T, p) : kNaN;
}

namespace {
MgElementState mixed_at_volume_newton(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double V,
                                      double lambda, double dT, double p_guess, const MgWarmStart* warm);
MgElementState mixed_at_volume_bracketed(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double V,
                                         double lambda, double dT, double p_guess);
} // namespace

MgElementState mg_element_at_volume(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double V,
                                    double lambda, double dT, double p_guess, const MgWarmStart* warm) {
    if (!(V > 0.0) || !(lambda >= 0.0 && lambda <= 1.0)) return {};
    if (lambda == 0.0 || lambda == 1.0) {
        const MieGruneisenParameters& m = lambda == 0.0 ? a : e;
        const double p = m.cold.pressure(V) + mg_thermal_pressure(m, V, dT);
        const double T = mg_isentrope_temperature(m, V) + dT;
        return lambda == 0.0 ? MgElementState{p, T, V, 0.0, 0, true} : MgElementState{p, T, 0.0, V, 0, true};
    }
    // A 3 x 3 Newton in (V_a, V_e, T) on
    //   w0 V_a + w1 V_e = V,   p_a(V_a, T) = p_e(V_e, T),   c0 (T - T_ra(V_a)) + c1 (T - T_re(V_e)) = c_mix dT,
    // from both phases' cold volumes at p_guess scaled to V (Cramer's rule: the system is small and well scaled);
    // where it fails (a hot phase near its spinodal), Brent on p.
    const MgElementState s = mixed_at_volume_newton(a, e, V, lambda, dT, p_guess, warm);
    return s.converged ? s : mixed_at_volume_bracketed(a, e, V, lambda, dT, p_guess);
}

namespace {

MgElementState mixed_at_volume_newton(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double V,
                                      double lambda, double dT, double p_guess, const MgWarmStart* warm) {
    const double w0 = 1.0 - lambda, w1 = lambda;
    const double c0 = w0 * a.cv_J_kgK, c1 = w1 * e.cv_J_kgK, cmix = c0 + c1;
    const bool from_warm = warm && warm->usable();
    double Va, Ve, T;
    if (from_warm) {
        Va = warm->V_parent;
        Ve = warm->V_product;
    } else {
        const double pg = std::isfinite(p_guess) ? p_guess : 0.0;
        Va = cold_start(a, pg);
        Ve = cold_start(e, pg);
    }
    const double scale = V / (w0 * Va + w1 * Ve);
    Va *= scale;
    Ve *= scale;
    if (from_warm) T = warm->T_K;
    else T = dT + (c0 * mg_isentrope_temperature(a, Va) + c1 * mg_isentrope_temperature(e, Ve)) / cmix;
    for (int it = 1; it <= kMaxIterations; ++it) {
        const PhaseEval ea = evaluate(a, Va, T), ee = evaluate(e, Ve, T);
        const double r1 = w0 * Va + w1 * Ve - V;
        const double r2 = ea.p - ee.p;
        const double r3 = c0 * (T - ea.Tr) + c1 * (T - ee.Tr) - cmix * dT;
        if (!(ea.dp_dV < 0.0) || !(ee.dp_dV < 0.0) || !std::isfinite(r1 + r2 + r3)) return {};
        // J = [[w0, w1, 0], [pa_V, -pe_V, pa_T - pe_T], [-c0 Tra', -c1 Tre', cmix]], J d = -r.
        const double J11 = w0, J12 = w1, J13 = 0.0;
        const double J21 = ea.dp_dV, J22 = -ee.dp_dV, J23 = ea.dp_dT - ee.dp_dT;
        const double J31 = -c0 * ea.dTr_dV, J32 = -c1 * ee.dTr_dV, J33 = cmix;
        const double det = J11 * (J22 * J33 - J23 * J32) - J12 * (J21 * J33 - J23 * J31) + J13 * (J21 * J32 - J22 * J31);
        if (!(std::abs(det) > 0.0)) return {};
        const double b1 = -r1, b2 = -r2, b3 = -r3;
        const double dVa = (b1 * (J22 * J33 - J23 * J32) - J12 * (b2 * J33 - J23 * b3) + J13 * (b2 * J32 - J22 * b3)) / det;
        const double dVe = (J11 * (b2 * J33 - J23 * b3) - b1 * (J21 * J33 - J23 * J31) + J13 * (J21 * b3 - b2 * J31)) / det;
        const double dTs = (J11 * (J22 * b3 - b2 * J32) - J12 * (J21 * b3 - b2 * J31) + b1 * (J21 * J32 - J22 * J31)) / det;
        const bool done = apply_step(a, e, Va, Ve, T, dVa, dVe, dTs);
        if (!(T > 0.0)) return {};
        if (done) {
            // The pressure of the final volumes (both phases agree to the Newton's accuracy; the mass-weighted mean).
            const double p = w0 * mg_pressure(a, Va, T) + w1 * mg_pressure(e, Ve, T);
            return {p, T, Va, Ve, it, true};
        }
    }
    return {};
}

// The mixed element at (V, lambda, dT) by Brent on p: g(p) = w0 V_a + w1 V_e - V with the phases' volumes of the
// element at (p, lambda, dT) (mg_element_at_pressure: its Newton, or its bracketed solve). g falls with p. From
// p_guess the bracket grows in steps that double (1 GPa first); where a phase stops existing on the way (p below its
// isotherm's minimum) the step is halved toward that edge. No state (an empty result) where V lies beyond every
// volume the mixture reaches while both phases exist.
MgElementState mixed_at_volume_bracketed(const MieGruneisenParameters& a, const MieGruneisenParameters& e, double V,
                                         double lambda, double dT, double p_guess) {
    const double w0 = 1.0 - lambda, w1 = lambda;
    const auto g = [&](double p) {
        const MgElementState st = mg_element_at_pressure(a, e, p, lambda, dT);
        if (!st.converged || !std::isfinite(st.V_parent) || !std::isfinite(st.V_product)) return kNaN;
        return w0 * st.V_parent + w1 * st.V_product - V;
    };
    double p0 = std::isfinite(p_guess) ? p_guess : 0.0;
    double g0 = g(p0);
    for (int k = 0; std::isnan(g0) && k < 40; ++k) g0 = g(p0 += 1e9);  // up into the range where both phases exist
    if (std::isnan(g0)) return {};
    const bool up = g0 > 0.0;  // the volume at p0 is too large: the root lies at higher p
    double p_far = p0, step = 1e9, p_edge = kNaN;
    for (int k = 0;; ++k) {
        if (k == 100) return {};
        const double p1 = up ? p_far + step : p_far - step;
        const double g1 = g(p1);
        if (std::isnan(g1)) {
            if (up) return {};
            p_edge = p1;  // below p_far's side a phase has ceased to exist: halve toward that edge
            step *= 0.5;
            if (step < 1e-6 * std::max(1e9, std::abs(p_far))) return {};
            continue;
        }
        if (up ? g1 <= 0.0 : g1 >= 0.0) {
            const double lo = std::min(p_far, p1), hi = std::max(p_far, p1);
            const double p = brent_or_nan(g, lo, hi);
            if (!std::isfinite(p)) return {};
            const MgElementState st = mg_element_at_pressure(a, e, p, lambda, dT);
            return {p, st.T_K, st.V_parent, st.V_product, 0, st.converged};
        }
        p_far = p1;
        if (std::isnan(p_edge)) step *= 2.0;
    }
}

} // namespace

} // namespace shockdem::thermo
