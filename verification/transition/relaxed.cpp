// transition.relaxed: the lattice's deviator relaxed (cases/flyer_plate_relaxed.toml: the study's plates and
// material with Option A and [bond_law] plastic_relaxation, flow stress 0, deviator-only rule; dem/plastic_relaxation
// .hpp) against the hydrodynamic picture sigma_xx = p (issue 18, item 5). At 1000 and 1600 m/s: P2's speed and the
// final sigma_xx against the two-jump onto the hydrodynamic curve (the eps Murnaghan pressure at V, static_curves.hpp)
// from the MEASURED P1 state (like for like: the P2 speed depends on P1's amplitude, 2.4 % per 0.27 GPa); the
// residual deviator and the default deck's P2 are shown (REPORT), and where P2 lands with iron's flow stress
// (cases/flyer_plate_flow_stress.toml, REPORT). Tolerance 2 %: the requirement for P2.
#include "verification/impact_runs.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"
#include "verification/transition/static_curves.hpp"
#include "verification/transition/transition_runs.hpp"

#include "run/runner.hpp"

#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

// The deck's impact at v (the CI plates with --quick) if it shows the two waves, else a FAIL row and nullptr.
const CachedImpact* two_wave_impact(verify::CaseContext& ctx, const char* deck, double v) {
    const auto& imp = cached_impact(deck, v, ctx.quick() ? run::quick_plate_overrides() : std::vector<std::string>{});
    if (imp.m.waves.size() == 2) return &imp;
    ctx.fail_with_error(fmt::format("{} m/s ({}): expected two waves, found {} ({}{})", v, deck, imp.m.waves.size(),
                                    imp.m.note, imp.m.refused.empty() ? "" : "; " + imp.m.refused));
    return nullptr;
}

void relaxed(verify::CaseContext& ctx) {
    const transition::FlyerCurves curves(study_iron().material);
    for (double v : {1000.0, 1600.0}) {
        const std::string id = fmt::format("v{:.0f}", v);
        const CachedImpact* found = two_wave_impact(ctx, "flyer_plate_relaxed.toml", v);
        if (!found) continue;
        const auto& imp = *found;
        const auto& p1 = imp.m.waves[0];
        const auto& p2 = imp.m.waves[1];
        const auto hyd = transition::two_jump(curves, p1.sigma_xx_Pa, 0.5 * v, transition::FinalCurve::Hydrodynamic);
        const std::string note = fmt::format("two jumps onto the hydrodynamic curve (sigma_xx = p_eps) from the measured P1 "
                                             "({:.4g} GPa); {} elements, {} snapshots",
                                             p1.sigma_xx_Pa * 1e-9, imp.particles, imp.m.snapshots_used);
        ctx.check(Basis::Analytic, id + "/p2_speed", "P2 speed (lab) vs the hydrodynamic two-jump", p2.us_m_s * 1e-3,
                  hyd.us2_lab * 1e-3, Tolerance::relative_to_reference(0.02), "km/s", note);
        ctx.check(Basis::Analytic, id + "/final_sigma", "sigma_xx behind P2 vs the hydrodynamic two-jump",
                  imp.m.final_state.sigma_xx_Pa * 1e-9, hyd.sigma2 * 1e-9, Tolerance::relative_to_reference(0.02), "GPa",
                  note);
        ctx.report(id + "/p2_vs_issue", "P2 speed vs the issue's 1D hydrodynamic solution", p2.us_m_s * 1e-3,
                   v == 1000.0 ? 2.65 : 4.24, "km/s",
                   fmt::format("issue 18 item 5; the default deck (cases/flyer_plate.toml, deviator ~2.46 GPa) runs P2 at "
                               "{} km/s; residual sigma_xx - p here {:.3f} GPa",
                               v == 1000.0 ? "3.01" : "4.45", imp.m.final_state.deviator_Pa * 1e-9));
    }
    // With iron's flow stress (cases/flyer_plate_flow_stress.toml: the exact rule, Y = 1 GPa): where P2 lands, shown
    // next to the hydrodynamic two-jump from the measured P1 (not checked: the lattice keeps a deviator of ~Y/2 there,
    // which the hydrodynamic curve lacks), and the residual deviator next to Y/2 (2D Tresca: sigma_xx - sigma_yy = Y).
    for (double v : {1000.0, 1600.0}) {
        const std::string id = fmt::format("flow_stress_v{:.0f}", v);
        const CachedImpact* found = two_wave_impact(ctx, "flyer_plate_flow_stress.toml", v);
        if (!found) continue;
        const auto& imp = *found;
        const auto& p1 = imp.m.waves[0];
        const auto hyd = transition::two_jump(curves, p1.sigma_xx_Pa, 0.5 * v, transition::FinalCurve::Hydrodynamic);
        ctx.report(id + "/p2_speed", "P2 speed with Y = 1 GPa vs the hydrodynamic two-jump from the measured P1",
                   imp.m.waves[1].us_m_s * 1e-3, hyd.us2_lab * 1e-3, "km/s",
                   fmt::format("P1 {:.4g} GPa; the issue's 1D hydro solution: {} km/s; the default deck: {} km/s",
                               p1.sigma_xx_Pa * 1e-9, v == 1000.0 ? "2.65" : "4.24", v == 1000.0 ? "3.01" : "4.45"));
        ctx.report(id + "/deviator", "sigma_xx - p behind P2 with Y = 1 GPa vs Y/2", imp.m.final_state.deviator_Pa * 1e-9,
                   0.5, "GPa", "2D Tresca with the mean relaxed to the EOS: sigma_xx - p = Y/2 in uniaxial strain");
    }
}

} // namespace

void add_transition_relaxed_cases(std::vector<verify::Case>& out) {
    out.push_back({"transition.relaxed",
                   "deviator relaxed (flyer_plate_relaxed.toml): P2 speed and final sigma_xx vs the hydrodynamic two-jump",
                   relaxed, verify::Cost{.quick_s = 6.0, .full_s = 28.0}});
}

} // namespace shockdem::verification
