// shock.high_speed: the study's flyer plate (cases/flyer_plate.toml, transition on) at 3000, 4000 and 6000 m/s,
// above the range in which its lattice holds a plateau (issue 18).
//  - The lattice's stability limit (dem/lattice_stability.hpp) against the second implementation's
//    (verification/reference/: the spec's closed-form Option A' law, mpmath, golden-section search in q).
//  - The model's own single-wave Hugoniot of the fully transformed lattice in the plate's width (the static
//    lattice response through analysis::shock_state_on_curve) against the reference's at up = v/2.
//  - The early plateau, before it breaks up (3000 m/s: to 0.3 us; 4000 m/s: to 0.1 us): up = v/2 and the
//    momentum jump (conservation), sigma_xx and V/V0 on the reference Hugoniot (independent). At 6000 m/s the
//    plateau breaks up as it forms (instability growth ~ 10 ns there): no early plateau to measure.
//  - The full run's row is refused exactly when the reference Hugoniot state lies beyond the reference limit.
// Tolerances: 1 % as shock.rankine_hugoniot (fits over >= 8 snapshots, plateaus of >= 4 bins); 0.5 % on up = v/2
// as issue 18 asks of a row; 2e-3 in V/V0 on the limit (the C++ samples q on a grid: tests/dem).
#include "dem/lattice_response.hpp"
#include "dem/lattice_stability.hpp"
#include "io/deck.hpp"
#include "run/build_simulation.hpp"
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"
#include "verification/transition/transition_runs.hpp"

#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

struct HighSpeed {
    double speed;
    const char* up_arg;       // the reference table's abscissa, up in km/s
    const char* early_end;    // run.end_time of the early-plateau run ("" = none)
    const char* early_every;  // its run.snapshot_interval
};
constexpr HighSpeed kSpeeds[] = {{3000, "1.5", "0.3us", "25ns"}, {4000, "2.0", "0.1us", "10ns"}, {6000, "3.0", "", ""}};

void high_speed(verify::CaseContext& ctx) {
    const io::Deck deck = io::load_deck(transition::flyer_plate_deck(), {});
    const dem::BondLawMaterial mat = run::bond_law_material(deck);
    const dem::BondLaw law = dem::make_bond_law(run::simulation_params(deck).bond_law, mat);
    const double angle = deck.geometry.lattice_angle_deg;
    const double rho0 = deck.material.initial_phase().data().rho0_kg_m3;
    const dem::StabilityWavevectors q{deck.geometry.width_m / deck.geometry.element_diameter_m, 96};
    const double limit = dem::uniaxial_stability_limit(law, mat, angle, 1.0, 0.5, q);
    const double limit_ref = reference::value("stability_limit_eps_3rows");
    ctx.check(Basis::Independent, "stability_limit_eps", "V/V0 below which the transformed lattice (plate width) is unstable",
              limit, limit_ref, Tolerance::absolute(2e-3), "-",
              fmt::format("3 rows periodic, rows along y; alpha lattice: {:.4f} (reference {:.4f})",
                          dem::uniaxial_stability_limit(law, mat, angle, 0.0, 0.5, q),
                          reference::value("stability_limit_alpha_3rows")));
    for (const HighSpeed& hs : kSpeeds) {
        const double v = hs.speed, up = 0.5 * v;
        const std::string id = fmt::format("v{:.0f}", v);
        const double a_ref = reference::value_at("hugoniot_eps_flyer_v_over_v0", up * 1e-3);
        const double s_ref = reference::value_at("hugoniot_eps_flyer_sigma", up * 1e-3);
        const auto st = analysis::shock_state_on_curve(
            [&](double a) { return dem::uniaxial_lattice_stress_fixed_parent_width(law, mat, angle, a, 1.0).sxx; }, rho0, up,
            0.5);
        ctx.check(Basis::Independent, id + "/model_hugoniot_v_over_v0",
                  fmt::format("V/V0 on the model's single-wave eps Hugoniot at up = {:.1f} km/s", up * 1e-3), st.v_over_v0,
                  a_ref, Tolerance::relative_to_reference(1e-4), "-",
                  "static lattice response in the plate's width vs the reference's closed form (table vs closed form ~1e-10)");
        ctx.check(Basis::Independent, id + "/model_hugoniot_sigma",
                  fmt::format("sigma_xx on the model's single-wave eps Hugoniot at up = {:.1f} km/s", up * 1e-3),
                  st.sigma_Pa * 1e-9, s_ref, Tolerance::relative_to_reference(1e-4), "GPa", "as above");
        // The full run (quick: the CI plates): refused exactly when the state the impact asks for is unstable.
        const auto& full = transition::impact(v, ctx.quick());
        const bool expect_refused = a_ref < limit_ref;
        ctx.check(Basis::Independent, id + "/refused", "Hugoniot row refused (1) or given (0)", full.m.refused.empty() ? 0.0 : 1.0,
                  expect_refused ? 1.0 : 0.0, Tolerance::absolute(0.0), "-",
                  fmt::format("reference state V/V0 = {:.4f} vs limit {:.4f}; {}", a_ref, limit_ref,
                              full.m.refused.empty() ? std::string("no refusal") : full.m.refused.substr(0, 160)));
        if (*hs.early_end == '\0') continue;
        const auto& early = transition::impact(
            v, false, {fmt::format("run.end_time={}", hs.early_end), fmt::format("run.snapshot_interval={}", hs.early_every)});
        if (early.m.waves.size() != 1) {
            ctx.fail_with_error(fmt::format("{} m/s: expected one wave on the early plateau, found {} ({})", v,
                                            early.m.waves.size(), early.m.note));
            continue;
        }
        const auto& w = early.m.waves[0];
        const std::string where = fmt::format("to {} ({} snapshots fitted), before the plateau breaks up", hs.early_end,
                                              early.m.snapshots_used);
        ctx.check(Basis::Conservation, id + "/early_up", "particle velocity behind the shock, early plateau", w.up_m_s, up,
                  Tolerance::relative_to_reference(5e-3), "m/s", "equal plates: up = v/2; " + where);
        ctx.check(Basis::Conservation, id + "/early_momentum", "sigma_xx vs rho0 Us up, early plateau", w.sigma_xx_Pa * 1e-9,
                  analysis::rayleigh_stress(rho0, w.us_m_s, w.up_m_s) * 1e-9, Tolerance::relative_to_reference(1e-2), "GPa",
                  "Rankine-Hugoniot momentum balance from rest; " + where);
        ctx.check(Basis::Independent, id + "/early_sigma", "sigma_xx of the early plateau vs the eps flyer Hugoniot at v/2",
                  w.sigma_xx_Pa * 1e-9, s_ref, Tolerance::relative_to_reference(1e-2), "GPa", where);
        ctx.check(Basis::Independent, id + "/early_compression", "1 - V/V0 of the early plateau vs the eps flyer Hugoniot",
                  1.0 - w.v_over_v0, 1.0 - a_ref, Tolerance::relative_to_reference(1e-2), "-", where);
    }
}

} // namespace

void add_shock_high_speed_cases(std::vector<verify::Case>& out) {
    out.push_back({"shock.high_speed",
                   "flyer plate at 3000, 4000, 6000 m/s: the lattice's stability limit, the model's eps Hugoniot, the early "
                   "plateau, and the rows refused beyond the limit",
                   high_speed, verify::Cost{.quick_s = 3.0, .full_s = 12.0}});
}

} // namespace shockdem::verification
