// thermo.reference_enthalpy: H0 of epsilon derived from "G_alpha = G_epsilon at 11.15 GPa, 300 K" (Table 1 a).
#include "core/units.hpp"
#include "thermo/phase_boundary.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"

#include <cmath>

namespace shockdem::verification {
namespace {

using units::GPa;
using units::J_per_g;
using verify::Tolerance;

// Independent closed form: at T = T0 the gamma0 terms of H and -T S cancel, so
//   G_i(p, T0) = H0_i - T0 S0_i + beta_i V0_i B0_i / (beta_i - 1) [x_i^(1 - 1/beta_i) - 1],
// and G_alpha = G_epsilon at (p, T0) gives H0_epsilon explicitly.
double murnaghan_work(const thermo::Phase& ph, double p) {
    const auto& e = ph.eos();
    return e.beta * e.V0_m3_kg * e.B0_Pa / (e.beta - 1.0) * (std::pow(e.x(p), 1.0 - 1.0 / e.beta) - 1.0);
}

void run(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const double p = study::p_eq_300K_GPa * GPa, T0 = m.T0_K;
    const double H0 = m.product.data().H0_J_kg;
    const double closed = m.parent.data().H0_J_kg - T0 * (m.parent.data().S0_J_kgK - m.product.data().S0_J_kgK) +
                          murnaghan_work(m.parent, p) - murnaghan_work(m.product, p);
    // GSL's Brent solve stops at a bracket of 1e-9 J/kg (1e-12 J/g); 1e-9 J/g leaves room for round-off in G.
    ctx.check("closed_form", "H0(epsilon) by GSL vs closed form at T = T0", H0 / J_per_g, closed / J_per_g,
              Tolerance::absolute(1e-9), "J/g", "closed form: gamma0 terms cancel at T = T0");
    ctx.check("equilibrium", "G_alpha - G_epsilon at 11.15 GPa, 300 K", m.gibbs_difference(p, 300.0) / J_per_g, 0.0,
              Tolerance::absolute(1e-9), "J/g", "the condition H0(epsilon) was derived from");
    // Table 1 prints 169 (three significant digits), so agreement means |H0 - 169| <= 0.5 J/g.
    ctx.check("study_value", "H0(epsilon) derived vs Table 1", H0 / J_per_g, study::H0_epsilon_J_g,
              Tolerance::absolute(0.5), "J/g", "Liu et al. 2014 Table 1 prints 169 J/g; tolerance = half its last digit");
}

} // namespace

void add_thermo_reference_enthalpy_cases(std::vector<verify::Case>& out) {
    out.push_back({"thermo.reference_enthalpy", "H0 of epsilon from G_alpha = G_epsilon at 11.15 GPa, 300 K", run});
}

} // namespace shockdem::verification
