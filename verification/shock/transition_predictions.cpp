// shock.transition_predictions: the DEM-free predictions that the transition.* cases compare the coupled DEM with
// (verification/transition/static_curves.hpp: the shock threshold on the alpha Hugoniot with its Rankine-Hugoniot
// heat, the two-jump state behind P2, the overdrive), against the independent implementation of the same
// construction (verification/reference/make_reference_table.py: its own Eqs. 3 and 8-10, quadrature for the
// heat, its own root finder). A disagreement here would mean the transition rows compare with a wrong number.
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"
#include "verification/transition/static_curves.hpp"

#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

// Both sides solve their roots to ~1e-14 in V/V0 (GSL Brent) or 1e-30 (mpmath) and evaluate smooth closed
// forms; dG enters through the code's thermo library, solved to 1e-14 in a: 1e-9 relative is round-off margin.
constexpr double kRel = 1e-9;
constexpr const char* kReference = "verification/reference/make_reference_table.py (mpmath)";

void run(verify::CaseContext& ctx) {
    const auto& mat = study_iron().material;
    const transition::FlyerCurves curves(mat);
    const auto th = transition::shock_threshold(mat, curves);
    const auto put = [&](const char* id, const char* quantity, double measured, const char* ref, const char* unit) {
        ctx.check(Basis::Independent, id, quantity, measured, reference::value(ref), Tolerance::relative_to_reference(kRel),
                  unit, kReference);
    };
    put("threshold_sigma", "shock threshold: sigma_xx where dG reaches dG_f behind an alpha jump", th.sigma_Pa * 1e-9,
        "shock_threshold_sigma", "GPa");
    put("threshold_v_over_v0", "shock threshold: V/V0", th.a, "shock_threshold_v_over_v0", "-");
    put("threshold_T", "shock threshold: T = T_r (Eq. 3) + RH heat / c_v", th.T_K, "shock_threshold_T", "K");
    put("threshold_heat", "shock threshold: Rankine-Hugoniot heat of the jump", th.heat_J_kg * 1e-3, "shock_threshold_heat",
        "J/g");
    put("threshold_up", "shock threshold: particle velocity", th.up_m_s, "shock_threshold_up", "m/s");
    const auto s = transition::two_jump(curves, th.sigma_Pa, 500.0);
    put("two_jump_sigma", "two jumps to u = 500 m/s: sigma_xx behind P2", s.sigma2 * 1e-9, "two_jump_u500_sigma", "GPa");
    put("two_jump_v_over_v0", "two jumps to u = 500 m/s: V/V0 behind P2", s.a2, "two_jump_u500_v_over_v0", "-");
    put("two_jump_us2", "two jumps to u = 500 m/s: P2 speed in the lab", s.us2_lab * 1e-3, "two_jump_u500_us2_lab", "km/s");
    for (double u : {500.0, 800.0}) {
        using transition::FinalCurve;
        for (FinalCurve fc : {FinalCurve::Hydrodynamic, FinalCurve::Lattice}) {
            if (fc == FinalCurve::Lattice && u == 500.0) continue;  // the rows above
            const char* tag = fc == FinalCurve::Lattice ? "lattice" : "hydro";
            const auto j = transition::two_jump(curves, th.sigma_Pa, u, fc);
            const std::string what = fc == FinalCurve::Lattice ? "the transformed lattice's curve"
                                                               : "the hydrodynamic curve (sigma_xx = p_eps)";
            const std::string key = fmt::format("two_jump_{}_u{:.0f}", tag, u);
            ctx.check(Basis::Independent, key + "_sigma",
                      fmt::format("two jumps to u = {:.0f} m/s on {}: sigma_xx behind P2", u, what), j.sigma2 * 1e-9,
                      reference::value(key + "_sigma"), Tolerance::relative_to_reference(kRel), "GPa", kReference);
            ctx.check(Basis::Independent, key + "_us2",
                      fmt::format("two jumps to u = {:.0f} m/s on {}: P2 speed in the lab", u, what), j.us2_lab * 1e-3,
                      reference::value(key + "_us2_lab"), Tolerance::relative_to_reference(kRel), "km/s", kReference);
        }
    }
    const auto od = transition::overdrive(curves, th.sigma_Pa);
    put("overdrive_sigma", "overdrive: sigma_xx where the Rayleigh line through P1 meets the transformed curve",
        od.sigma_Pa * 1e-9, "overdrive_sigma", "GPa");
    put("overdrive_impact", "overdrive: symmetric impact speed", od.impact_m_s, "overdrive_impact_speed", "m/s");
}

} // namespace

void add_shock_transition_prediction_cases(std::vector<verify::Case>& out) {
    out.push_back({"shock.transition_predictions",
                   "the DEM-free threshold, two-jump and overdrive predictions vs the independent implementation", run,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
