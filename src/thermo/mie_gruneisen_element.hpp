#pragma once
// The state of one element in the Mie-Grueneisen model (mie_gruneisen.hpp; material file `thermal_pressure =
// "mie-gruneisen"`), as the coupling and the kinetics need it. SI units. Exception-free: a state that cannot be solved
// comes back with NaN (the callers name the element).
//
// An element carries its product mass fraction lambda and its thermal temperature dT (the kinetics' dT_irr): for a pure
// phase dT = T - T_r(V), the temperature above the isentrope through (V0, T0) at the element's volume, so that
//     p = p_c(V) + (Gamma/V) c_v dT,   T = T_r(V) + dT,   E = H0 + E_c(V) + c_v dT       (exact, closed form).
// The energy equation de = T ds - p dV with E of that form gives c_v d(dT) = q dt - p_th dV, p_th = (Gamma/V) c_v dT:
// heat raises dT, and the thermal pressure's work on the lattice lowers it (the coupling books that work).
// A mixed element has both phases at one pressure and one temperature (local equilibrium, as the study's mixture), and
// its dT is defined by its thermal energy: c_v(lambda) dT = (1 - lambda) c_va (T - T_ra(V_a)) + lambda c_ve (T - T_re(V_e)),
// c_v(lambda) the mass average (mixture_rules.hpp), so that E = sum w_k (H0k + E_ck(V_k)) + c_v(lambda) dT and the same
// energy equation holds; it reduces to the pure phases' definition at lambda = 0 and 1.
//   at given (V, lambda, dT): unknowns p, T (and V_a, V_e): (1 - lambda) V_a + lambda V_e = V, p_k(V_k, T) = p;
//   at given (p, lambda, dT): unknown T (the kinetics' driver is p).
// At dT = 0 a pure phase is on its isentrope: p = p_c(V), T = T_r(V) (for q = -1 and a Murnaghan curve, the study's
// Eq. 3 at that pressure).
#include "thermo/mie_gruneisen.hpp"

#include <cmath>

namespace shockdem::thermo {

// One phase at (p, T): its volume and the derivatives the solvers need.
struct MgPhasePoint {
    double V_m3_kg = 0.0;
    double dp_dV = 0.0;     // (dp/dV)_T [Pa kg/m^3]
    double dp_dT = 0.0;     // (dp/dT)_V = (Gamma/V) c_v
    double T_r_K = 0.0;     // T_r(V)
    double dTr_dV = 0.0;    // dT_r/dV = -T_r Gamma / V
    bool ok() const { return V_m3_kg > 0.0; }
};
// V(p, T) by Newton from the cold curve's volume (2-4 steps to 1e-14 V0), on the isotherm's stable branch (dp/dV < 0);
// where the Newton fails, a bracketed search (a march in V and Brent); V = NaN where the phase has no mechanically
// stable state at (p, T) (p below the isotherm's minimum: a hot phase past its spinodal).
MgPhasePoint mg_phase_at(const MieGruneisenParameters& m, double p_Pa, double T_K);
// The thermal pressure (Gamma/V) c_v dT of a pure phase.
double mg_thermal_pressure(const MieGruneisenParameters& m, double V_m3_kg, double dT_K);
// G = F(V, T) + p V at (p, T) (NaN where V(p, T) fails).
double mg_gibbs(const MieGruneisenParameters& m, double p_Pa, double T_K);
// G = F(V, T) + p V at a volume already solved for (p, T) (G is stationary in V there: a solver's error enters squared).
double mg_gibbs_at(const MieGruneisenParameters& m, double V_m3_kg, double T_K, double p_Pa);
// H = E(V, T) + p V at (p, T) (NaN where V(p, T) fails), and at a volume already solved for (p, T).
double mg_enthalpy(const MieGruneisenParameters& m, double p_Pa, double T_K);
double mg_enthalpy_at(const MieGruneisenParameters& m, double V_m3_kg, double T_K, double p_Pa);
double mg_entropy(const MieGruneisenParameters& m, double p_Pa, double T_K);

struct MgElementState {
    double p_Pa = 0.0, T_K = 0.0;
    double V_parent = 0.0, V_product = 0.0;  // each phase's specific volume (the absent phase's too)
    int iterations = 0;
    bool converged = false;
};
// G continued past the phase's existence: at (p, T) where the phase has no stable state (p below its isotherm's minimum
// p_s at V_s), G_s + V_s (p - p_s) = F(V_s, T) + p V_s, the tangent of G(p) at the end of its curve (dG/dp = V): C1 in
// p where the phase stops existing. The kinetics' dG of an element whose absent phase (zero weight) is past its
// spinodal (the hot impact seam at >= 4 km/s): a modelling choice, documented in docs/model.md §2a. NaN where even
// that cannot be found (p above the range, 0.2 V0).
double mg_gibbs_continued(const MieGruneisenParameters& m, double p_Pa, double T_K);
// The element at (p, lambda, dT): its temperature (Newton; where it fails, Brent on T with each phase's volume on its
// stable branch). A phase of zero weight with no stable state at the (p, T) found has V = NaN.
MgElementState mg_element_at_pressure(const MieGruneisenParameters& parent, const MieGruneisenParameters& product,
                                      double p_Pa, double lambda, double dT_K);
// A mixture solve's start from a nearby state (the coupling's: step 2's state of the same step, which a restart
// recomputes): both phases' volumes and T.
struct MgWarmStart {
    double V_parent = 0.0, V_product = 0.0, T_K = 0.0;
    bool usable() const {
        return V_parent > 0.0 && V_product > 0.0 && T_K > 0.0 && std::isfinite(V_parent + V_product + T_K);
    }
};
// The element at (V, lambda, dT): its pressure and temperature. A mixture: a Newton in (V_parent, V_product, T) from
// `warm` scaled to V where given and usable, else from both phases' cold volumes at p_guess_Pa; Brent on p where it
// fails. The Newton (quadratic) stops once its step is below 1e-10 of V0 and of T, so the start moves the result in its
// last bits only.
MgElementState mg_element_at_volume(const MieGruneisenParameters& parent, const MieGruneisenParameters& product,
                                    double V_m3_kg, double lambda, double dT_K, double p_guess_Pa,
                                    const MgWarmStart* warm = nullptr);

} // namespace shockdem::thermo
