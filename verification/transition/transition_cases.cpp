// transition.*: the coupled alpha -> epsilon transition in the DEM (cases/flyer_plate.toml), against predictions
// computed without the DEM (static_curves.hpp: the study's EOS, the Option A' bond-law design, the Rankine-Hugoniot
// jump conditions and the model's temperature rule) and against conservation laws.
#include "verification/registry.hpp"
#include "verification/study_material.hpp"
#include "verification/transition/static_curves.hpp"
#include "verification/transition/transition_runs.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Tolerance;
using transition::impact;

// Speeds of the regimes: below the ~13 GPa threshold (7.7 GPa), between threshold and overdrive, above overdrive
// (the static prediction puts overdrive near 2.1 km/s, so 2.6 km/s is well above it).
constexpr double kOneWave = 400.0, kTwoWaves = 1000.0, kOverdriven = 2600.0;

std::string run_note(const transition::TransitionImpact& imp) {
    return fmt::format("{} at {} m/s: {} elements to {:.3g} us, {} snapshots fitted", imp.deck, imp.speed_m_s, imp.particles,
                       imp.end_time_s * 1e6, imp.m.snapshots_used);
}

void shock_threshold(verify::CaseContext& ctx) {
    const auto& mat = study_iron().material;
    const transition::FlyerCurves curves(mat);
    const auto th = transition::shock_threshold(mat, curves);
    const auto& imp = impact(kTwoWaves, ctx.quick());
    if (imp.m.waves.size() != 2) {
        ctx.fail_with_error(fmt::format("{} m/s: expected two waves, found {} ({})", kTwoWaves, imp.m.waves.size(), imp.m.note));
        return;
    }
    const auto& p1 = imp.m.waves[0];
    // What it tests: the coupled DEM starts the transformation where its own thermodynamics says dG reaches dG_f
    // on the shock path. Tolerance 3 %, not the 1 % first asked for, because of a measured discretisation error:
    // the front of the discrete lattice overshoots its plateau, the transformation starts in that transient, and
    // the P1 plateau sits below the threshold by an amount that shrinks at about first order in dt and d
    // (`shockdem converge`, docs/convergence.md: 12.55 / 12.69 / 12.76 GPa at Courant 0.2 / 0.1 / 0.05, and
    // 12.50 / 12.69 / 12.81 GPa at d = 18 / 9 / 4.5 um with tau fixed, against the prediction 12.92 GPa). The deck's
    // resolution sits 1.5-2 % low; 3 % bounds that error with margin. The 1 % statement is checked where it holds,
    // on the converged model: transition.convergence extrapolates P1 to d -> 0 (12.95 GPa, +0.2 %) and checks the
    // d = 2.25 um run (12.86 GPa, -0.5 %). docs/verification.md says so plainly.
    ctx.check(verify::Basis::Analytic, "p1_sigma_vs_prediction", "P1 amplitude (sigma_xx behind the first wave) vs the threshold without the DEM",
              p1.sigma_xx_Pa * 1e-9, th.sigma_Pa * 1e-9, Tolerance::relative_to_reference(0.03), "GPa",
              fmt::format("prediction: alpha Hugoniot (Murnaghan, Option A' uniaxial) + Rankine-Hugoniot heat {:.3f} J/g "
                          "(T = {:.2f} K) until dG = dG_f (GSL Brent); {}",
                          th.heat_J_kg * 1e-3, th.T_K, run_note(imp)));
    ctx.check(verify::Basis::Analytic, "p1_temperature_vs_prediction", "temperature behind P1 vs T_r(p) + RH heat / c_v at the threshold",
              p1.temperature_K, th.T_K, Tolerance::absolute(2.0), "K",
              "2 K: the RH heat is 6.7 K; the plateau T is a mean over elements that rang differently in the front");
    ctx.report("p1_vs_study", "P1 amplitude vs the study's shock threshold (§3.1)", p1.sigma_xx_Pa * 1e-9,
               study::p_shock_threshold_GPa, "GPa",
               "study: 12.95 GPa on its simulated Hugoniot; its equations give the prediction above");
    ctx.report("p1_vs_experiment", "P1 amplitude vs the measured transition stress on the Hugoniot", p1.sigma_xx_Pa * 1e-9,
               13.0, "GPa", "Barker & Hollenbach 1974; Boettger & Wallace 1997: 13 GPa");
    ctx.check(verify::Basis::Analytic, "p1_lambda", "epsilon fraction behind P1 (untransformed)", p1.lambda, 0.0, Tolerance::absolute(1e-3), "-",
              "first order starts from lambda = 0; nothing behind P1 is above the threshold");
}

void wave_count(verify::CaseContext& ctx) {
    for (const double v : {kOneWave, kTwoWaves, kOverdriven}) {
        const auto& imp = impact(v, ctx.quick());
        const double expected = v == kTwoWaves ? 2.0 : 1.0;
        const char* why = v == kOneWave ? "below the threshold (~7.7 GPa): one alpha shock"
                          : v == kTwoWaves ? "between threshold and overdrive: P1 (alpha shock) + P2 (transformation wave)"
                                           : "above overdrive: one shock into the transformed state";
        ctx.check(verify::Basis::Analytic, fmt::format("v{:.0f}/waves", v), fmt::format("waves in the target at {} m/s", v),
                  static_cast<double>(imp.m.waves.size()), expected, Tolerance::absolute(0.0), "-",
                  fmt::format("{}; {}", why, run_note(imp)));
    }
    const auto& od = impact(kOverdriven, ctx.quick());
    if (!od.m.waves.empty())
        ctx.check(verify::Basis::Analytic, "v2600/lambda", "epsilon fraction behind the overdriven shock", od.m.final_state.lambda, 1.0,
                  Tolerance::absolute(0.01), "-",
                  "fully transformed; 0.01: the plateau average reaches into the relaxation zone behind the front, "
                  "lambda = 1 - exp(-t/tau) over Us tau ln(1/rtol) ~ 0.7 mm");
}

void jump_conditions(verify::CaseContext& ctx) {
    // Each wave between the plateau ahead (k-1) and behind (k), lab frame, rho = rho0 / a:
    //   mass      (D - u_{k-1}) / a_{k-1} = (D - u_k) / a_k
    //   momentum  sigma_k - sigma_{k-1} = (rho0 / a_{k-1}) (D - u_{k-1}) (u_k - u_{k-1})
    // 1 %: the requirement; front-fit and plateau errors are ~0.05-0.1 % (shock.rankine_hugoniot).
    for (const double v : {kTwoWaves, kOverdriven, kOneWave}) {
        const auto& imp = impact(v, ctx.quick());
        double u0 = 0.0, a0 = 1.0, s0 = 0.0;
        for (std::size_t k = 0; k < imp.m.waves.size(); ++k) {
            const auto& w = imp.m.waves[k];
            const double D = w.fit.speed;  // lab frame (the target is at rest)
            const std::string id = fmt::format("v{:.0f}/P{}", v, k + 1);
            ctx.check(verify::Basis::Conservation, id + "_mass", fmt::format("P{} at {} m/s: mass flux behind / ahead", k + 1, v),
                      (D - w.up_m_s) / w.v_over_v0, (D - u0) / a0, Tolerance::relative_to_reference(0.01), "m/s",
                      "Rankine-Hugoniot mass balance across the wave; " + run_note(imp));
            ctx.check(verify::Basis::Conservation, id + "_momentum", fmt::format("P{} at {} m/s: sigma_xx jump vs rho u_rel du", k + 1, v),
                      (w.sigma_xx_Pa - s0) * 1e-9, imp.rho0 / a0 * (D - u0) * (w.up_m_s - u0) * 1e-9,
                      Tolerance::relative_to_reference(0.01), "GPa", "Rankine-Hugoniot momentum balance across the wave");
            u0 = w.up_m_s;
            a0 = w.v_over_v0;
            s0 = w.sigma_xx_Pa;
        }
    }
}

void two_jump(verify::CaseContext& ctx) {
    const auto& mat = study_iron().material;
    const transition::FlyerCurves curves(mat);
    const auto th = transition::shock_threshold(mat, curves);
    const auto& imp = impact(kTwoWaves, ctx.quick());
    if (imp.m.waves.size() != 2) {
        ctx.fail_with_error(fmt::format("{} m/s: expected two waves, found {}", kTwoWaves, imp.m.waves.size()));
        return;
    }
    // Equal plates: the final particle velocity is v/2 by symmetry. State 1 at the predicted threshold.
    const auto s = transition::two_jump(curves, th.sigma_Pa, 0.5 * kTwoWaves);
    const auto& f = imp.m.final_state;
    const std::string note = fmt::format(
        "prediction without the DEM: alpha jump to the threshold {:.4g} GPa, then the Lagrangian RH jump onto the "
        "transformed lattice's static curve in the flyer geometry (sigma_eps(a) = p_eps(a_e) a / a_e, static_curves.hpp); "
        "{}",
        th.sigma_Pa * 1e-9, run_note(imp));
    // 2 %: the requirement. The prediction assumes lambda = 1 behind P2 (first order completes) and a
    // steady two-wave structure; the measurement errors are ~0.1 %.
    ctx.check(verify::Basis::Analytic, "final_sigma", "sigma_xx behind P2 vs the two-jump prediction", f.sigma_xx_Pa * 1e-9, s.sigma2 * 1e-9,
              Tolerance::relative_to_reference(0.02), "GPa", note);
    ctx.check(verify::Basis::Analytic, "final_v_over_v0", "V/V0 behind P2 vs the two-jump prediction", f.v_over_v0, s.a2,
              Tolerance::relative_to_reference(0.02), "-", note);
    // The P2 speed is not compared here: it depends on the P1 amplitude (2.4 % for the 0.27 GPa P1 deficit above);
    // transition.jump_conditions checks it against the measured states on both sides.
    ctx.check(verify::Basis::Analytic, "final_lambda", "epsilon fraction behind P2", f.lambda, 1.0, Tolerance::absolute(0.01), "-",
              "first-order kinetics above the reverse threshold completes the transformation; 0.01: the plateau "
              "average reaches into the relaxation zone behind P2 (lambda = 1 - exp(-t/tau))");
    // The lattice's deviatoric stress behind P2 (issue 18, item 5): the isotropic radius change under the plate's
    // lateral constraint leaves sigma_xx above the EOS pressure; at the measured V/V0 the closed forms give
    // sigma_eps(a) - p_eps(a). 2 %: the plateau averages of sigma_xx and p are each good to ~0.1 %.
    const double dev_pred = curves.sigma_eps(f.v_over_v0) - curves.pressure_eps(f.v_over_v0);
    ctx.check(verify::Basis::Analytic, "final_deviator", "sigma_xx - p behind P2 (the lattice's deviator)",
              f.deviator_Pa * 1e-9, dev_pred * 1e-9, Tolerance::relative_to_reference(0.02), "GPa",
              fmt::format("sigma_eps(a) - p_eps(a) at the measured V/V0 = {:.5f} (static_curves.hpp)", f.v_over_v0));
    // What the deviator does to P2: the DEM's P2 speed and final sigma_xx next to the two-jump predictions on the
    // lattice's curve (the model's own) and on the hydrodynamic curve (sigma_xx = p: a 1D hydrodynamic solution
    // of the study's equations). Shown, not checked: the model is not expected to be hydrodynamic.
    const auto hyd = transition::two_jump(curves, th.sigma_Pa, 0.5 * kTwoWaves, transition::FinalCurve::Hydrodynamic);
    const auto& p2 = imp.m.waves[1];
    const double p2_lab = p2.us_m_s;  // relative to the target at rest: the lab speed
    ctx.table({"p2_vs_hydrodynamic",
               fmt::format("P2 at {:.0f} m/s; source 0 = the DEM (cases/flyer_plate.toml), 1 = two jumps onto the "
                           "lattice's curve, 2 = two jumps onto the hydrodynamic curve (sigma_xx = p)",
                           kTwoWaves),
               {"source", "p2_speed_km_s", "final_sigma_xx_GPa", "deviator_GPa"},
               {{0.0, p2_lab * 1e-3, f.sigma_xx_Pa * 1e-9, f.deviator_Pa * 1e-9},
                {1.0, s.us2_lab * 1e-3, s.sigma2 * 1e-9, (s.sigma2 - curves.pressure_eps(s.a2)) * 1e-9},
                {2.0, hyd.us2_lab * 1e-3, hyd.sigma2 * 1e-9, 0.0}}});
}

void overdrive(verify::CaseContext& ctx) {
    const auto& mat = study_iron().material;
    const transition::FlyerCurves curves(mat);
    const auto th = transition::shock_threshold(mat, curves);
    const auto od = transition::overdrive(curves, th.sigma_Pa);
    ctx.report("static_sigma", "overdrive stress: Rayleigh line through P1 meets the transformed static curve",
               od.sigma_Pa * 1e-9, 36.0, "GPa",
               fmt::format("study §3.1: the two waves merge above ~36 GPa; experiments 31-37 GPa (Barker & Hollenbach "
                           "1974, Bancroft et al. 1956). The model's own construction (no DEM) is the measured value: "
                           "V/V0 = {:.4f}, u_p = {:.0f} m/s, i.e. a symmetric impact at {:.0f} m/s",
                           od.a, od.up_m_s, od.impact_m_s));
    // The DEM bracket: two waves below the predicted speed, one above. Near overdrive the two waves run at nearly
    // the same speed and separate slowly: two waves are resolved once (D1 - D2) t_end exceeds several profile bins
    // (the front finder needs 4 flat bins between the fronts). The study's plates (1 us) give that 15 % below the
    // predicted overdrive (1800 m/s: D1 - D2 = 0.3 km/s, ~11 bins; at 1900 and 2000 m/s the two waves are still
    // there, the single "wave" found runs slower than P1, but they are closer than 4 bins); the quick plates
    // (0.45 us) do not resolve them even 20 % below (one wave found at 1670 m/s). Full size only.
    if (ctx.quick()) return;
    const double margin = 0.15;
    const double lo = (1.0 - margin) * od.impact_m_s, hi = (1.0 + margin) * od.impact_m_s;
    const auto& below = impact(std::round(lo / 10.0) * 10.0, ctx.quick());
    const auto& above = impact(std::round(hi / 10.0) * 10.0, ctx.quick());
    ctx.check(verify::Basis::Analytic, "dem_below", fmt::format("waves at {:.0f} m/s ({:.0f} % below the predicted overdrive)", below.speed_m_s, 100 * margin),
              static_cast<double>(below.m.waves.size()), 2.0, Tolerance::absolute(0.0), "-", run_note(below));
    ctx.check(verify::Basis::Analytic, "dem_above", fmt::format("waves at {:.0f} m/s ({:.0f} % above the predicted overdrive)", above.speed_m_s, 100 * margin),
              static_cast<double>(above.m.waves.size()), 1.0, Tolerance::absolute(0.0), "-", run_note(above));
    if (!above.m.waves.empty())
        ctx.report("dem_sigma_above", "sigma_xx of the single overdriven wave just above overdrive",
                   above.m.final_state.sigma_xx_Pa * 1e-9, 36.0, "GPa", "study: ~36 GPa at overdrive");
}

void energy_ledger(verify::CaseContext& ctx) {
    const auto& imp = impact(kTwoWaves, ctx.quick());
    const double e0 = imp.initial.energy(), e1 = imp.final.energy();
    // 1e-4 of the impact kinetic energy: the requirement. Velocity Verlet at Courant 0.1 conserves the
    // energy of the transition-off flyer to ~1e-5; the damping work is a first-order estimate (~0.6 % of the
    // dissipated energy, here ~1 % of the impact energy).
    ctx.check(verify::Basis::Conservation, "closure", "|E_end - E_0| / impact kinetic energy, E = K + U + D - W_model (damping and transition on)",
              std::abs(e1 - e0) / imp.impact_kinetic_J, 0.0, Tolerance::absolute(1e-4), "-",
              fmt::format("K0 = {:.6g} J; at the end K = {:.6g}, U = {:.6g}, D = {:.6g}, W_model = {:.6g} J; {}",
                          imp.impact_kinetic_J, imp.final.kinetic, imp.final.potential, imp.final.dissipated,
                          imp.final.model_work, run_note(imp)));
    ctx.check(verify::Basis::Conservation, "momentum", "x momentum change / initial momentum", std::abs(imp.final.px - imp.initial.px) / imp.initial.px, 0.0,
              Tolerance::absolute(1e-12), "-", "pair forces are equal and opposite: round-off only");
}

} // namespace

void add_transition_cases(std::vector<verify::Case>& out) {
    out.push_back({"transition.shock_threshold", "P1 amplitude of the coupled DEM vs the model's shock threshold", shock_threshold,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.05}});
    out.push_back({"transition.wave_count", "one wave below threshold, two between, one above overdrive", wave_count,
                   verify::Cost{.quick_s = 1.3, .full_s = 7.0}});
    out.push_back({"transition.jump_conditions", "mass and momentum conservation across every wave", jump_conditions,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"transition.two_jump", "final state behind P2 vs the two-jump Rankine-Hugoniot prediction", two_jump,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"transition.overdrive", "overdrive: static Rayleigh-line construction and the DEM bracket", overdrive,
                   verify::Cost{.quick_s = 0.01, .full_s = 5.0}});
    out.push_back({"transition.energy_ledger", "energy ledger closure with damping and the transition on", energy_ledger,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
