// thermo.thresholds: pressures at which dG reaches the study's activation energies (isothermal at 300 K and
// along the isentropes of Eq. 3), energies at the study's critical pressures, and the study's statements.
#include "core/units.hpp"
#include "io/material_file.hpp"
#include "thermo/phase_boundary.hpp"
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace shockdem::verification {
namespace {

using units::GPa;
using units::J_per_g;
using verify::Basis;
using verify::Tolerance;

// Against the Python table (roots to 1e-30 relative, printed to 15 digits): the code's pressures are solved to
// ~1e-9 GPa, so 1e-7 GPa (factor 100); temperatures on an isentrope then move by dT/dp ~ 3 K/GPa x 1e-9 GPa, so
// 1e-6 K; dG evaluated directly is round-off only (~1e-12 of G ~ 100 J/g), so 1e-8 J/g.
constexpr double kPressureGPa = 1e-7, kTemperatureK = 1e-6, kEnergyJ_g = 1e-8;
constexpr const char* kReference = "verification/reference/make_reference_table.py (mpmath)";

// Round-trip tolerance on dG at a solved pressure: the pressure is solved to ~1e-9 GPa and dG/dp ~ 7 J/g/GPa,
// so |dG - target| ~ 1e-8 J/g; 1e-7 J/g allows for round-off.
constexpr double kRoundTripJ_g = 1e-7;

void isothermal(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const double pf = thermo::threshold_pressure_isothermal(m, study::dG_forward_J_g * J_per_g, 300.0);
    const double pb = thermo::threshold_pressure_isothermal(m, study::dG_reverse_J_g * J_per_g, 300.0);
    ctx.check(Basis::Independent, "forward_p_300K_independent", "pressure where dG = 13.40 J/g at 300 K", pf / GPa,
              reference::value("p_threshold_300K_forward"), Tolerance::absolute(kPressureGPa), "GPa", kReference);
    ctx.check(Basis::Independent, "reverse_p_300K_independent", "pressure where dG = -8.24 J/g at 300 K", pb / GPa,
              reference::value("p_threshold_300K_reverse"), Tolerance::absolute(kPressureGPa), "GPa", kReference);
    ctx.check(Basis::Consistency, "forward_round_trip", "dG at the 300 K forward threshold pressure",
              m.gibbs_difference(pf, 300.0) / J_per_g, study::dG_forward_J_g, Tolerance::absolute(kRoundTripJ_g), "J/g",
              "solver round trip");
    ctx.check(Basis::Consistency, "reverse_round_trip", "dG at the 300 K reverse threshold pressure",
              m.gibbs_difference(pb, 300.0) / J_per_g, study::dG_reverse_J_g, Tolerance::absolute(kRoundTripJ_g), "J/g",
              "solver round trip");
    ctx.report("forward_p_300K", "pressure where dG = 13.40 J/g at 300 K", pf / GPa, study::p_forward_300K_GPa, "GPa",
               fmt::format("NOT REPRODUCED: Eqs. 8-10 with Table 1 give {:.3f} GPa, the study states 13.37 GPa "
                           "({:+.2f} GPa). Reaching 13.37 GPa would need dG_f = {:.2f} J/g",
                           pf / GPa, pf / GPa - study::p_forward_300K_GPa,
                           thermo::threshold_energy(m, study::p_forward_300K_GPa * GPa, 300.0) / J_per_g));
    ctx.report("reverse_p_300K", "pressure where dG = -8.24 J/g at 300 K", pb / GPa, study::p_reverse_GPa, "GPa",
               fmt::format("NOT REPRODUCED at 300 K: the equations give {:.3f} GPa, the study states 9.80 GPa ({:+.2f} GPa)",
                           pb / GPa, pb / GPa - study::p_reverse_GPa));
}

void isentropes(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const double p_iso = thermo::threshold_pressure_isothermal(m, study::dG_forward_J_g * J_per_g, 300.0);
    for (const thermo::Phase* path : {&m.parent, &m.product}) {
        const auto& name = path->data().name;
        const double pf = thermo::threshold_pressure_isentrope(m, study::dG_forward_J_g * J_per_g, *path);
        const double pb = thermo::threshold_pressure_isentrope(m, study::dG_reverse_J_g * J_per_g, *path);
        ctx.check(Basis::Consistency, fmt::format("forward_round_trip_{}", name),
                  fmt::format("dG at the forward threshold on the {} isentrope", name),
                  m.gibbs_difference(pf, path->isentrope_temperature(pf)) / J_per_g, study::dG_forward_J_g,
                  Tolerance::absolute(kRoundTripJ_g), "J/g", "solver round trip, T from Eq. 3");
        for (const auto& [dir, p] : {std::pair{"forward", pf}, std::pair{"reverse", pb}}) {
            ctx.check(Basis::Independent, fmt::format("{}_p_isentrope_{}_independent", dir, name),
                      fmt::format("{} threshold pressure on the {} isentrope", dir, name), p / GPa,
                      reference::value(fmt::format("p_threshold_isentrope_{}_{}", name, dir)), Tolerance::absolute(kPressureGPa),
                      "GPa", kReference);
            ctx.check(Basis::Independent, fmt::format("{}_T_isentrope_{}_independent", dir, name),
                      fmt::format("temperature at the {} threshold on the {} isentrope (Eq. 3)", dir, name),
                      path->isentrope_temperature(p), reference::value(fmt::format("T_threshold_isentrope_{}_{}", name, dir)),
                      Tolerance::absolute(kTemperatureK), "K", kReference);
        }
        ctx.report(fmt::format("forward_p_isentrope_{}", name),
                   fmt::format("pressure where dG = 13.40 J/g on the {} isentrope", name), pf / GPa,
                   study::p_shock_threshold_GPa, "GPa",
                   fmt::format("study: shock threshold ~12.95 GPa on its simulated Hugoniot (a hotter path than an "
                               "isentrope, so not like for like). The {} isentrope gives {:.3f} GPa at {:.1f} K{}",
                               name, pf / GPa, path->isentrope_temperature(pf),
                               std::abs(pf / GPa - study::p_shock_threshold_GPa) < 0.005
                                   ? ": agrees to the printed digits" : ""));
        ctx.report(fmt::format("reverse_p_isentrope_{}", name),
                   fmt::format("pressure where dG = -8.24 J/g on the {} isentrope", name), pb / GPa, study::p_reverse_GPa,
                   "GPa",
                   fmt::format("study: 9.80 GPa 'at room temperature'; the {} isentrope gives {:.3f} GPa at {:.1f} K",
                               name, pb / GPa, path->isentrope_temperature(pb)));
    }
    const double p_isen = thermo::threshold_pressure_isentrope(m, study::dG_forward_J_g * J_per_g, m.parent);
    ctx.report("heating_drop", "300 K threshold minus alpha-isentrope threshold for dG = 13.40 J/g", (p_iso - p_isen) / GPa,
               study::shock_heating_drop_GPa, "GPa",
               fmt::format("NOT REPRODUCED: the study attributes 13.37 - 12.95 = 0.42 GPa to shock heating; its own "
                           "equations put the 300 K threshold at {:.3f} GPa and heating along the isentrope lowers it by "
                           "{:.3f} GPa. Whether the Hugoniot's extra heating explains the rest is the coupled DEM's test",
                           p_iso / GPa, (p_iso - p_isen) / GPa));
}

void energies(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const double dGf = thermo::threshold_energy(m, study::p_forward_300K_GPa * GPa, 300.0);
    const double dGb = thermo::threshold_energy(m, study::p_reverse_GPa * GPa, 300.0);
    ctx.check(Basis::Independent, "dG_13.37GPa_independent", "dG at 13.37 GPa, 300 K", dGf / J_per_g,
              reference::value("dG_at_13.37GPa_300K"), Tolerance::absolute(kEnergyJ_g), "J/g", kReference);
    ctx.check(Basis::Independent, "dG_9.80GPa_independent", "dG at 9.80 GPa, 300 K", dGb / J_per_g,
              reference::value("dG_at_9.80GPa_300K"), Tolerance::absolute(kEnergyJ_g), "J/g", kReference);
    ctx.report("dG_13.37GPa", "dG at 13.37 GPa, 300 K", dGf / J_per_g, study::dG_forward_J_g, "J/g",
               "NOT REPRODUCED: the study pairs 13.40 J/g with 13.37 GPa at 300 K");
    ctx.report("dG_9.80GPa", "dG at 9.80 GPa, 300 K", dGb / J_per_g, study::dG_reverse_J_g, "J/g",
               "NOT REPRODUCED: the study pairs -8.24 J/g with 9.80 GPa at 300 K");
    // The material-file path that takes critical pressures instead of energies must invert exactly.
    // Take the shipped file and swap its threshold energies for the study's critical pressures.
    std::ifstream in(io::default_material_path());
    std::stringstream ss;
    ss << in.rdbuf();
    std::string text = ss.str();
    const auto swap_line = [&](const std::string& key, const std::string& replacement) {
        const auto at = text.find("\n" + key) + 1;  // the key at a line start, not in a comment
        if (at == 0) throw std::runtime_error("shipped material file has no " + key);
        text.replace(at, text.find('\n', at) - at, replacement);
    };
    swap_line("forward_threshold_dG", "forward_critical_pressure = \"13.37 GPa\"\ncritical_temperature = \"300 K\"");
    swap_line("reverse_threshold_dG", "reverse_critical_pressure = \"9.80 GPa\"");
    const auto mp = io::load_material_string(text, "<thresholds-as-pressures>").material;
    ctx.check(Basis::Consistency, "pressure_input_round_trip", "300 K threshold pressure of a file that gives 13.37 GPa",
              thermo::threshold_pressure_isothermal(mp, mp.thresholds.dG_forward_J_kg, 300.0) / GPa, study::p_forward_300K_GPa,
              Tolerance::absolute(1e-6), "GPa", "critical pressure -> energy at load -> pressure again");
}

void dG_figure(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    verify::Series iso{"300 K", {}, {}, "line"}, ia{"alpha isentrope", {}, {}, "line"}, ie{"epsilon isentrope", {}, {}, "line"};
    for (double p = 9.0; p <= 14.0 + 1e-9; p += 0.05) {
        iso.x.push_back(p);
        iso.y.push_back(m.gibbs_difference(p * GPa, 300.0) / J_per_g);
        ia.x.push_back(p);
        ia.y.push_back(m.gibbs_difference(p * GPa, m.parent.isentrope_temperature(p * GPa)) / J_per_g);
        ie.x.push_back(p);
        ie.y.push_back(m.gibbs_difference(p * GPa, m.product.isentrope_temperature(p * GPa)) / J_per_g);
    }
    const verify::Series fwd{"dG_f = 13.40 J/g", {9.0, 14.0}, {study::dG_forward_J_g, study::dG_forward_J_g}, "line"};
    const verify::Series rev{"dG_b = -8.24 J/g", {9.0, 14.0}, {study::dG_reverse_J_g, study::dG_reverse_J_g}, "line"};
    const verify::Series claims{"study: 13.37 and 9.80 GPa at 300 K",
                                {study::p_forward_300K_GPa, study::p_reverse_GPa},
                                {study::dG_forward_J_g, study::dG_reverse_J_g}, "markers"};
    ctx.figure({"thermo_dG", "G_alpha - G_epsilon vs pressure", "p (GPa)", "dG (J/g)", {iso, ia, ie, fwd, rev, claims},
                "Where each curve crosses a threshold line is the threshold pressure on that path; the markers are "
                "where the study places them at 300 K."});
    // d(dG)/dp at 12 GPa, 300 K: the code's dG by central difference against the Python table's derivative of
    // its own dG (at T = T0 it is V_alpha - V_epsilon). h = 0.01 GPa: truncation ~ h^2/6 V''/V ~ 1e-9 relative,
    // round-off ~ 1e-13 J/kg / h ~ 1e-11 relative; 1e-6 relative is far above both and far below any modelling error.
    const double p0 = 12.0 * GPa, h = 0.01 * GPa;
    const double fd = (m.gibbs_difference(p0 + h, 300.0) - m.gibbs_difference(p0 - h, 300.0)) / (2 * h);
    ctx.check(Basis::Independent, "dG_slope_12GPa", "d(dG)/dp at 12 GPa, 300 K (finite difference of the code's dG)",
              fd / units::cm3_per_g, reference::value("ddG_dp_12GPa_300K"), Tolerance::relative_to_reference(1e-6), "cm3/g",
              kReference);
}

} // namespace

void add_thermo_threshold_cases(std::vector<verify::Case>& out) {
    out.push_back({"thermo.threshold_isothermal", "threshold pressures at 300 K for dG_f = 13.40, dG_b = -8.24 J/g", isothermal,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"thermo.threshold_isentrope", "threshold pressures along the alpha and epsilon isentropes (Eq. 3)", isentropes,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"thermo.threshold_energy", "threshold energies for 13.37 and 9.80 GPa at 300 K", energies,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"thermo.dG_curves", "dG(p) at 300 K and along the isentropes", dG_figure,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
