// thermo.boundary: equilibrium boundary G_alpha = G_epsilon, its Clausius-Clapeyron slope, the T(p) table
// and figure with the static anchors (spec §3, §6).
#include "core/units.hpp"
#include "thermo/phase_boundary.hpp"
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using units::GPa;
using verify::Basis;
using verify::Tolerance;

// Pressures from the code's GSL Brent solves (1e-9 GPa requested) against the Python table (1e-30 relative,
// printed to 15 digits): 1e-7 GPa leaves a factor 100 for the solver's stopping rule.
constexpr double kPressureGPa = 1e-7;

void boundary_at_300K(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    // The shipped file derives H0(epsilon) from this very point, so the boundary must return to it to the
    // solver tolerance (1e-9 GPa requested; 1e-6 GPa allows for the two chained root solves).
    ctx.check(Basis::Consistency, "p_eq_300K", "equilibrium pressure at 300 K", thermo::equilibrium_pressure(m, 300.0) / GPa,
              study::p_eq_300K_GPa, Tolerance::absolute(1e-6), "GPa", "round trip of the H0(epsilon) derivation");
    // With Table 1's printed H0 = 169 J/g instead of the derived value the boundary moves by < 1 MPa.
    thermo::TwoPhaseMaterial printed = m;
    auto d = printed.product.data();
    d.H0_J_kg = study::H0_epsilon_J_g * units::J_per_g;
    printed.product = thermo::Phase(d, m.T0_K);
    const double p_printed = thermo::equilibrium_pressure(printed, 300.0) / GPa;
    ctx.check(Basis::Independent, "p_eq_300K_printed_H0", "equilibrium pressure at 300 K with H0(epsilon) = 169 J/g as printed",
              p_printed, reference::value("p_eq_300K_printed_H0"), Tolerance::absolute(kPressureGPa), "GPa",
              "verification/reference/make_reference_table.py (mpmath)");
    ctx.report("p_eq_300K_printed_H0_vs_study", "equilibrium pressure at 300 K with H0(epsilon) = 169 J/g vs the study",
               p_printed, study::p_eq_300K_GPa, "GPa",
               std::abs(p_printed - study::p_eq_300K_GPa) <= 0.005
                   ? "REPRODUCED to the printed digits: Liu et al. 2014 §3, the boundary passes 11.15 GPa at 300 K"
                   : "NOT REPRODUCED: Liu et al. 2014 §3 puts the boundary at 11.15 GPa at 300 K");
    // Static anchors (spec §6): not the same quantity as an equilibrium boundary, shown for context.
    ctx.report("static_onset_room_T", "model p_eq(300 K) vs static alpha->epsilon onset at room temperature",
               thermo::equilibrium_pressure(m, 300.0) / GPa, 13.0, "GPa",
               "Takahashi & Bassett 1964 observe ~13 GPa on compression; the onset lies above the equilibrium "
               "pressure by the hysteresis, so the model's 11.15 GPa boundary below it is expected, not a mismatch");
    const double p760 = thermo::equilibrium_pressure(m, 760.0) / GPa;
    const double p300 = thermo::equilibrium_pressure(m, 300.0) / GPa;
    ctx.report("triple_point", "model p_eq(760 K) vs the alpha-gamma-epsilon triple point (~11 GPa at ~760 K)", p760, 11.0,
               "GPa",
               fmt::format("Bundy 1965; the model has no gamma phase. Its boundary runs {:.2f} GPa below the triple point, "
                           "about as far as its 300 K point lies below the 13 GPa static onset: its mean slope "
                           "300-760 K, {:.0f} K/GPa, is close to the {:.0f} K/GPa of the line through the two anchors",
                           11.0 - p760, 460.0 / (p760 - p300), 460.0 / (11.0 - 13.0)));
}

void clapeyron(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    verify::DataTable murnaghan{"thermo_clapeyron", "boundary slope dT/dp: model (dV/dS) vs dV/dS with isothermal Murnaghan volumes",
                                {"T_K", "dT_dp_K_GPa", "dT_dp_murnaghan_K_GPa"}, {}};
    for (double T : {300.0, 500.0, 700.0, 900.0}) {
        // Central difference of p_eq(T) with h = 0.5 K: truncation error ~ h^2 p''' / 6 ~ 1e-9 relative here;
        // the root solves contribute ~1e-9 GPa / (1 K * slope) ~ 1e-8 relative. 1e-6 relative is far above both.
        const double h = 0.5;
        const double dp_dT = (thermo::equilibrium_pressure(m, T + h) - thermo::equilibrium_pressure(m, T - h)) / (2 * h);
        const double p = thermo::equilibrium_pressure(m, T);
        const double fd_dT_dp = 1.0 / dp_dT * GPa;  // K/GPa
        ctx.check(Basis::Consistency, fmt::format("slope_{:.0f}K", T),
                  fmt::format("dT/dp of the boundary at {:.0f} K: dV/dS vs finite difference", T),
                  thermo::clapeyron_slope_K_per_Pa(m, p, T) * GPa, fd_dT_dp, Tolerance::relative_to_reference(1e-6), "K/GPa",
                  "Clausius-Clapeyron identity between two code paths (dV from dG/dp of the model's Gibbs energies)");
        // The Python table differentiates its own dG implicitly at 40 digits; the code's slope is evaluated at a
        // pressure good to 1e-10 relative, so 1e-8 relative is a bar the closed-form slope must meet.
        ctx.check(Basis::Independent, fmt::format("slope_{:.0f}K_independent", T),
                  fmt::format("dT/dp of the boundary at {:.0f} K vs the independent implementation", T),
                  thermo::clapeyron_slope_K_per_Pa(m, p, T) * GPa, reference::value_at("clapeyron_dT_dp", T),
                  Tolerance::relative_to_reference(1e-8), "K/GPa", "-(d dG/dp)/(d dG/dT) on dG = 0, mpmath");
        murnaghan.rows.push_back({T, thermo::clapeyron_slope_K_per_Pa(m, p, T) * GPa,
                                  thermo::clapeyron_slope_murnaghan_K_per_Pa(m, p, T) * GPa});
    }
    // Not a check: what dV/dS gives with the isothermal Murnaghan volumes. Equal at T0 (there the Murnaghan
    // volume is the Gibbs volume); away from T0 Eqs. 9-10 imply a thermal expansion (dG/dp = V_M + (T - T0)
    // gamma0 cv x^(1/beta-1)/(beta B0)), so the Murnaghan-volume slope is off the model's own boundary.
    ctx.table(murnaghan);
}

void boundary_table(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    verify::DataTable t{"thermo_boundary", "alpha/epsilon equilibrium boundary of the model, 200-1000 K", {"T_K", "p_GPa"}, {}};
    verify::Series model{"model (Eqs. 8-10, Table 1)", {}, {}, "line"};
    for (double T = 200.0; T <= 1000.0 + 1e-9; T += 25.0) {
        const double p = thermo::equilibrium_pressure(m, T) / GPa;
        t.rows.push_back({T, p});
        model.x.push_back(p);
        model.y.push_back(T);
    }
    ctx.table(t);
    ctx.figure({"thermo_boundary",
                "alpha/epsilon phase boundary",
                "p (GPa)",
                "T (K)",
                {model,
                 {"static onset, room T (Takahashi & Bassett 1964)", {13.0}, {300.0}, "markers"},
                 {"alpha-gamma-epsilon triple point (Bundy 1965)", {11.0}, {760.0}, "markers"}},
                "Model boundary T(p) with the static anchors of spec §6. The model has no gamma phase."});
    // Every tabulated point must lie on the boundary: max |dG| over the table, to the root tolerance
    // (1e-9 GPa times dG/dp ~ 6 J/g/GPa is ~1e-8 J/g; 1e-7 J/g leaves a margin for round-off in G ~ 1e-10).
    double worst = 0.0;
    for (const auto& row : t.rows) worst = std::max(worst, std::abs(m.gibbs_difference(row[1] * GPa, row[0])) / units::J_per_g);
    ctx.check(Basis::Consistency, "table_on_boundary", "max |G_alpha - G_epsilon| over the tabulated boundary", worst, 0.0,
              Tolerance::absolute(1e-7), "J/g", "round trip: each row solved by GSL Brent, dG evaluated again");
    // The boundary against the second implementation, every 100 K (300 K is the H0 derivation point, above).
    for (double T = 200.0; T <= 1000.0 + 1e-9; T += 100.0) {
        if (T == 300.0) continue;
        ctx.check(Basis::Independent, fmt::format("p_eq_{:.0f}K", T), fmt::format("equilibrium pressure at {:.0f} K", T),
                  thermo::equilibrium_pressure(m, T) / GPa, reference::value_at("p_eq", T), Tolerance::absolute(kPressureGPa),
                  "GPa", "verification/reference/make_reference_table.py (mpmath root of Eqs. 8-10)");
    }
}

} // namespace

void add_thermo_phase_boundary_cases(std::vector<verify::Case>& out) {
    out.push_back({"thermo.boundary", "equilibrium boundary at 300 K and static anchors", boundary_at_300K,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"thermo.clapeyron", "Clausius-Clapeyron slope vs finite differences of p_eq(T)", clapeyron,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"thermo.boundary_table", "boundary T(p) from 200 to 1000 K (table and figure)", boundary_table,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
