#include "run/shock_acceptance.hpp"

#include "core/error.hpp"
#include "dem/lattice_response.hpp"
#include "dem/lattice_stability.hpp"
#include "run/build_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::run {
namespace {

constexpr double kUpTolerance = 5e-3;    // test 1, relative
constexpr double kJumpTolerance = 2e-2;  // test 2, relative to the jump

// Momentum and mass jumps of wave k from the plateau ahead (k - 1; the undisturbed state for k = 0), as relative
// misfits: sigma_k - sigma_a = rho_a (D - u_a)(u_k - u_a) and rho_a (D - u_a) = rho_k (D - u_k), with D the
// wave's speed relative to the undisturbed material (WaveState::us_m_s) and u the particle velocity relative
// to it.
std::string jump_misfit(const analysis::ShockMeasurement& m, double rho0) {
    double u_a = 0.0, s_a = 0.0, v_a = 1.0;
    for (std::size_t k = 0; k < m.waves.size(); ++k) {
        const auto& w = m.waves[k];
        const double D = w.us_m_s;
        const double ds = w.sigma_xx_Pa - s_a;
        const double s_pred = rho0 / v_a * (D - u_a) * (w.up_m_s - u_a);
        const double v_pred = v_a * (D - w.up_m_s) / (D - u_a);
        const double e_s = (s_pred - ds) / std::max(std::abs(ds), 1e9);
        const double e_v = (v_pred - w.v_over_v0) / std::max(std::abs(v_a - w.v_over_v0), 1e-3);
        if (!(std::abs(e_s) <= kJumpTolerance) || !(std::abs(e_v) <= kJumpTolerance))
            return fmt::format("wave {} does not satisfy the jump conditions from the plateau ahead of it (momentum "
                               "{:+.1f} %, mass {:+.1f} % of the jump; steady waves: < {:.0f} %): no steady plateau",
                               k + 1, 100 * e_s, 100 * e_v, 100 * kJumpTolerance);
        u_a = w.up_m_s;
        s_a = w.sigma_xx_Pa;
        v_a = w.v_over_v0;
    }
    return {};
}

} // namespace

ShockVerdict judge_shock(const io::Deck& deck, const analysis::ShockMeasurement& m) {
    ShockVerdict v;
    if (m.waves.empty()) {
        v.refused = "no shock front found" + (m.note.empty() ? std::string() : ": " + m.note);
        return v;
    }
    if (deck.geometry.setup == io::SetupKind::Polycrystal) return v;
    const double rho0 = deck.material.initial_phase().data().rho0_kg_m3;
    const auto& fin = m.final_state;
    const dem::BondLawMaterial mat = bond_law_material(deck);
    const dem::BondLaw law = dem::make_bond_law(simulation_params(deck).bond_law, mat);
    const dem::StabilityWavevectors q{deck.geometry.width_m / deck.geometry.element_diameter_m, 96};
    const double angle = deck.geometry.lattice_angle_deg;
    auto limit_at = [&](double lam) { return dem::uniaxial_stability_limit(law, mat, angle, lam, 0.5, q); };
    // 3 first: a plateau the lattice cannot hold is the cause whatever else the numbers show. Not with plastic
    // relaxation: the limit is the elastic lattice's, and a relaxed lattice's rest lengths are not that lattice's
    // (its plateaus are judged by tests 1 and 2 alone).
    const bool elastic_lattice = !deck.bond_law.plastic_relaxation;
    for (std::size_t k = 0; elastic_lattice && k < m.waves.size(); ++k) {
        const auto& w = m.waves[k];
        const double lam = std::clamp(w.lambda, 0.0, 1.0);
        if (dem::plateau_stability(law, mat, angle, w.v_over_v0, lam, q).stable) continue;
        v.stability_limit_v_over_v0 = limit_at(lam);
        v.refused = fmt::format("the plateau behind wave {} (V/V0 = {:.4f}, lambda = {:.2f}, sigma_xx = {:.4g} GPa) is "
                                "beyond the lattice's stability limit V/V0 = {:.4f}: the uniaxially strained lattice of "
                                "this bond law has an unstable lattice wave there, and the plateau breaks up "
                                "(docs/mechanics.md, \"Lattice stability\")",
                                k + 1, w.v_over_v0, lam, w.sigma_xx_Pa * 1e-9, v.stability_limit_v_over_v0);
        return v;
    }
    // 1. The final particle velocity momentum conservation fixes.
    if (deck.geometry.setup == io::SetupKind::FlyerPlate && deck.boundary.left == io::LeftBoundary::Free)
        v.expected_up_m_s = 0.5 * deck.geometry.impact_speed_m_s;
    else if (deck.geometry.setup == io::SetupKind::RigidWall)
        v.expected_up_m_s = deck.geometry.impact_speed_m_s;
    if (!m.note.empty()) v.refused = m.note;
    if (v.refused.empty() && v.expected_up_m_s > 0.0) {
        const double e = fin.up_m_s / v.expected_up_m_s - 1.0;
        if (!(std::abs(e) <= kUpTolerance))
            v.refused = fmt::format("the particle velocity behind the last wave is {:.4g} km/s, the impact gives {:.4g} "
                                    "km/s ({:+.2f} %, more than {:.1f} %): the final state is not a steady plateau of "
                                    "this run",
                                    fin.up_m_s * 1e-3, v.expected_up_m_s * 1e-3, 100 * e, 100 * kUpTolerance);
    }
    // 2. Jump conditions wave by wave.
    if (v.refused.empty()) v.refused = jump_misfit(m, rho0);
    if (v.refused.empty() || !(v.expected_up_m_s > 0.0) || !elastic_lattice) return v;
    // Refused: say whether the state the impact asks for is one the lattice can hold. The model's own single-wave
    // Hugoniot (the static lattice response in the plateau's geometry, fully transformed where the transition is
    // on, analysis::shock_state_on_curve) at the expected particle velocity, against the stability limit.
    const double lam = deck.material.transition ? 1.0 : 0.0;
    try {
        const auto st = analysis::shock_state_on_curve(
            [&](double a) { return dem::uniaxial_lattice_stress_fixed_parent_width(law, mat, angle, a, lam).sxx; }, rho0,
            v.expected_up_m_s, 0.5);
        v.stability_limit_v_over_v0 = limit_at(lam);
        if (st.v_over_v0 < v.stability_limit_v_over_v0)
            v.refused += fmt::format("; the model's own single-wave Hugoniot at up = {:.4g} km/s (lambda = {:g}) puts "
                                     "the plateau at V/V0 = {:.4f}, sigma_xx = {:.4g} GPa, beyond the lattice's stability "
                                     "limit V/V0 = {:.4f}, where it breaks up (docs/mechanics.md, \"Lattice stability\")",
                                     v.expected_up_m_s * 1e-3, lam, st.v_over_v0, st.sigma_Pa * 1e-9,
                                     v.stability_limit_v_over_v0);
    } catch (const SolverError&) {
        // No state on the curve down to V/V0 = 0.5: the refusal stands without the explanation.
    }
    return v;
}

std::vector<std::string> hugoniot_order_violations(std::vector<HugoniotPoint> rows) {
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.speed_m_s < b.speed_m_s; });
    std::vector<std::string> out;
    for (std::size_t k = 1; k < rows.size(); ++k) {
        const auto &lo = rows[k - 1], &hi = rows[k];
        if (hi.speed_m_s > lo.speed_m_s && !(hi.sigma_xx_Pa > lo.sigma_xx_Pa && hi.v_over_v0 < lo.v_over_v0))
            out.push_back(fmt::format("{:g} and {:g} m/s (sigma_xx {:.4g} -> {:.4g} GPa, V/V0 {:.5f} -> {:.5f})", lo.speed_m_s,
                                      hi.speed_m_s, lo.sigma_xx_Pa * 1e-9, hi.sigma_xx_Pa * 1e-9, lo.v_over_v0, hi.v_over_v0));
    }
    return out;
}

} // namespace shockdem::run
