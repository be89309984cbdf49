#pragma once
// Murnaghan equation of state of one phase (study Eq. 9/10 ingredients; spec §3):
//   p(V) = B0 [ (V0/V)^beta - 1 ],   V(p) = V0 (1 + p/B0)^(-1/beta),
// with B0 = K_T / beta (K_T the isothermal bulk modulus at p = 0, beta = dK/dp).
// All SI: p in Pa, V in m^3/kg. Header-only because the DEM calls it per element per step.
#include <cmath>

namespace shockdem::thermo {

struct MurnaghanEos {
    double V0_m3_kg = 0.0;  // specific volume at p = 0, T = T0
    double B0_Pa = 0.0;     // K_T / beta
    double beta = 0.0;      // pressure derivative of the bulk modulus

    static MurnaghanEos from_bulk_modulus(double rho0_kg_m3, double KT_Pa, double beta) {
        return {1.0 / rho0_kg_m3, KT_Pa / beta, beta};
    }

    // x = p/B0 + 1 > 0 is the variable all of Eqs. 3, 9, 10 are written in; p <= -B0 has no volume.
    double x(double p_Pa) const { return p_Pa / B0_Pa + 1.0; }
    double pressure(double V_m3_kg) const { return B0_Pa * (std::pow(V0_m3_kg / V_m3_kg, beta) - 1.0); }
    double pressure_at_ratio(double V_over_V0) const { return B0_Pa * (std::pow(V_over_V0, -beta) - 1.0); }
    double volume(double p_Pa) const { return V0_m3_kg * std::pow(x(p_Pa), -1.0 / beta); }
    // dV/dp = -V / (beta B0 x): used by Newton solvers.
    double dvolume_dpressure(double p_Pa) const { return -volume(p_Pa) / (beta * B0_Pa * x(p_Pa)); }
    // Isothermal bulk modulus K(p) = -V dp/dV = beta B0 x = K_T + beta p.
    double bulk_modulus(double p_Pa) const { return beta * B0_Pa * x(p_Pa); }
    double min_pressure() const { return -B0_Pa; }
};

} // namespace shockdem::thermo
