#pragma once
// The study's Table 1 (Liu et al. 2014), typed in for the cases' analytic references, so that a reference never
// takes its parameters from the code under test. thermo.table1 checks that the shipped materials/iron.toml holds
// the same numbers (a consistency row: if it fails, the references below describe another material).
#include <cmath>

namespace shockdem::verification::table1 {

struct PhaseRow {
    double rho0, gamma0, cv, S0, KT, beta;  // kg/m^3, -, J/(kg K), J/(kg K), Pa, -
    double V0() const { return 1.0 / rho0; }
    double B0() const { return KT / beta; }
    // Murnaghan (Table 1 EOS): p(V/V0) and V(p).
    double pressure_at_ratio(double a) const { return B0() * (std::pow(a, -beta) - 1.0); }
    double volume(double p) const { return V0() * std::pow(1.0 + p / B0(), -1.0 / beta); }
    // Eq. 3 through T0.
    double isentrope_T(double p, double T0) const { return T0 * std::exp(gamma0 * (std::pow(p / B0() + 1.0, 1.0 / beta) - 1.0)); }
};

inline constexpr PhaseRow alpha{7870.0, 1.68, 441.4, 489.0, 166e9, 4.25};
inline constexpr PhaseRow epsilon{8280.0, 2.24, 446.0, 539.0, 139.6e9, 4.4};
inline constexpr double H0_alpha_J_kg = 79.3e3;
inline constexpr double T0_K = 300.0;
// tau = d / v_m with v_m = 1 km/s (§2.3): 9 um -> 9 ns; lambda0 of Eq. 11.
inline constexpr double v_m_m_s = 1000.0;
inline constexpr double lambda0_first = 0.0, lambda0_second = 0.001;

} // namespace shockdem::verification::table1
