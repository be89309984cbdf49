#pragma once
// The cold curve p_c(V) of one phase: the pressure of its isentrope through (V0, T0) in the Mie-Grueneisen free energy
// (mie_gruneisen.hpp), in one of three forms, each given by V0, K0 = -V dp/dV at V0 and K0' = dK/dp at V0. SI units
// (p in Pa, V in m^3/kg). With a = V/V0 and f = a^(1/3):
//   Murnaghan:  p = B0 (a^-K0' - 1), B0 = K0/K0'                          (the study's Table 1 form; MurnaghanEos)
//   Vinet:      p = 3 K0 (1 - f) f^-2 exp[eta (1 - f)], eta = 1.5 (K0' - 1)
//   BM3:        p = 1.5 K0 (f^-7 - f^-5) [1 + c (f^-2 - 1)], c = 0.75 (K0' - 4)   (3rd-order Birch-Murnaghan)
// energy(V) = integral_V^V0 p dV' (E_c of the free energy), in closed form (derived in docs/model.md §2b):
//   Murnaghan:  B0 V0 [(a^(1 - K0') - 1)/(K0' - 1) - (1 - a)]
//   Vinet:      9 K0 V0 / eta^2 [1 + (eta x - 1) e^(eta x)],   x = 1 - f
//   BM3:        9 K0 V0 / 16 [K0' (y - 1)^3 + (y - 1)^2 (6 - 4 y)],   y = f^-2
// bulk_modulus_at_volume(V) = -V dp/dV, also closed:
//   Murnaghan:  K0 a^-K0'
//   Vinet:      K0 f^-2 e^(eta x) [2 + (eta - 1) f - eta f^2]
//   BM3:        K0 [(3.5 y^3.5 - 2.5 y^2.5)(1 + c (y - 1)) + c (y^4.5 - y^3.5)]
// volume(p): Murnaghan in closed form; Vinet and BM3 by GSL Brent on V/V0 over the branch where K > 0 (from the
// spinodal, where K = 0 and p is least, into compression); SolverError where p is not reached there.
#include "thermo/murnaghan.hpp"

#include <string_view>

namespace shockdem::thermo {

enum class ColdCurveForm { Murnaghan, Vinet, BirchMurnaghan3 };

// "murnaghan", "vinet", "birch-murnaghan-3" (the material file's eos_form spellings).
std::string_view cold_curve_form_name(ColdCurveForm f);

struct ColdCurve {
    ColdCurveForm form = ColdCurveForm::Murnaghan;
    double V0_m3_kg = 0.0;  // specific volume at p = 0
    double K0_Pa = 0.0;     // -V dp/dV at V0
    double K0_prime = 0.0;  // dK/dp at V0 (Murnaghan: beta)

    // Murnaghan: bit-identical arithmetic to MurnaghanEos::from_bulk_modulus(rho0, K0, K0') (B0 = K0 / K0').
    static ColdCurve murnaghan(double rho0_kg_m3, double K0_Pa, double K0_prime) {
        return {ColdCurveForm::Murnaghan, 1.0 / rho0_kg_m3, K0_Pa, K0_prime};
    }
    static ColdCurve vinet(double rho0_kg_m3, double K0_Pa, double K0_prime) {
        return {ColdCurveForm::Vinet, 1.0 / rho0_kg_m3, K0_Pa, K0_prime};
    }
    static ColdCurve birch_murnaghan3(double rho0_kg_m3, double K0_Pa, double K0_prime) {
        return {ColdCurveForm::BirchMurnaghan3, 1.0 / rho0_kg_m3, K0_Pa, K0_prime};
    }
    // The same curve as the Murnaghan EOS (K0 = beta B0: within one rounding of the K_T the EOS was built from).
    static ColdCurve from_murnaghan(const MurnaghanEos& e) {
        return {ColdCurveForm::Murnaghan, e.V0_m3_kg, e.beta * e.B0_Pa, e.beta};
    }
    // The Murnaghan EOS of a Murnaghan curve (B0 = K0 / K0'); throws std::logic_error for the other forms, which have
    // no Murnaghan equivalent (callers check `form` first and refuse with their own message).
    MurnaghanEos to_murnaghan() const;

    double pressure(double V_m3_kg) const;
    // p at a = V/V0. Murnaghan: MurnaghanEos::pressure_at_ratio's arithmetic exactly, B0 (a^-K0' - 1) (the bond laws
    // are calibrated on it, so a Murnaghan material's DEM keeps its bits); the other forms pressure(a V0).
    double pressure_at_ratio(double V_over_V0) const;
    double energy(double V_m3_kg) const;                  // integral_V^V0 p dV'
    double bulk_modulus_at_volume(double V_m3_kg) const;  // -V dp/dV
    // Both at once (one cube root and one exponential for Vinet), each with the arithmetic of the two above.
    void pressure_and_modulus(double V_m3_kg, double& p_Pa, double& K_Pa) const;
    double volume(double p_Pa) const;                     // SolverError where p is not on the K > 0 branch
    // The least pressure the curve reaches (Murnaghan: -B0, approached as V -> infinity; Vinet, BM3: at the spinodal).
    double min_pressure() const;
    // V/V0 of the spinodal (K = 0) of Vinet and BM3: Vinet in closed form, BM3 by Brent; Murnaghan: +infinity.
    double spinodal_ratio() const;
};

} // namespace shockdem::thermo
