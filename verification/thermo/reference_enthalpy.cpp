// thermo.reference_enthalpy: H0 of epsilon derived from "G_alpha = G_epsilon at 11.15 GPa, 300 K" (Table 1 a).
#include "core/units.hpp"
#include "thermo/phase_boundary.hpp"
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"
#include "verification/table1.hpp"

#include <cmath>

namespace shockdem::verification {
namespace {

using units::GPa;
using units::J_per_g;
using verify::Basis;
using verify::Tolerance;

// Closed form typed here from Table 1: at T = T0 the gamma0 terms of H and -T S cancel, so
//   G_i(p, T0) = H0_i - T0 S0_i + beta_i V0_i B0_i / (beta_i - 1) [x_i^(1 - 1/beta_i) - 1],  x_i = p/B0_i + 1,
// and G_alpha = G_epsilon at (p, T0) gives H0_epsilon explicitly.
double murnaghan_work(const table1::PhaseRow& ph, double p) {
    const double x = p / ph.B0() + 1.0;
    return ph.beta * ph.V0() * ph.B0() / (ph.beta - 1.0) * (std::pow(x, 1.0 - 1.0 / ph.beta) - 1.0);
}

void run(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const double p = study::p_eq_300K_GPa * GPa, T0 = table1::T0_K;
    const double H0 = m.product.data().H0_J_kg;
    const double closed = table1::H0_alpha_J_kg - T0 * (table1::alpha.S0 - table1::epsilon.S0) +
                          murnaghan_work(table1::alpha, p) - murnaghan_work(table1::epsilon, p);
    // GSL's Brent solve stops at a bracket of 1e-9 J/kg (1e-12 J/g); 1e-9 J/g leaves room for round-off in G.
    ctx.check(Basis::Analytic, "closed_form", "H0(epsilon) by GSL vs closed form at T = T0", H0 / J_per_g, closed / J_per_g,
              Tolerance::absolute(1e-9), "J/g", "closed form typed from Table 1: gamma0 terms cancel at T = T0");
    // The Python table evaluates Eqs. 8-10 at 40 digits and rounds to 15: the same 1e-9 J/g bar.
    ctx.check(Basis::Independent, "independent", "H0(epsilon) vs the independent implementation", H0 / J_per_g,
              reference::value("H0_epsilon"), Tolerance::absolute(1e-9), "J/g",
              "verification/reference/make_reference_table.py (mpmath)");
    ctx.check(Basis::Consistency, "equilibrium", "G_alpha - G_epsilon at 11.15 GPa, 300 K",
              m.gibbs_difference(p, 300.0) / J_per_g, 0.0, Tolerance::absolute(1e-9), "J/g",
              "round trip: the condition H0(epsilon) was derived from");
    ctx.report("study_value", "H0(epsilon) derived vs Table 1", H0 / J_per_g, study::H0_epsilon_J_g, "J/g",
               std::abs(H0 / J_per_g - study::H0_epsilon_J_g) <= 0.5
                   ? "REPRODUCED to the printed digits: Liu et al. 2014 Table 1 prints 169 J/g"
                   : "NOT REPRODUCED: Liu et al. 2014 Table 1 prints 169 J/g");
}

} // namespace

void add_thermo_reference_enthalpy_cases(std::vector<verify::Case>& out) {
    out.push_back({"thermo.reference_enthalpy", "H0 of epsilon from G_alpha = G_epsilon at 11.15 GPa, 300 K", run,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
