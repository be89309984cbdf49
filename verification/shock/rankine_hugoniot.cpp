// shock.rankine_hugoniot: flyer impacts on alpha iron below 13 GPa (transition off). The measured wave speed
// Us, plateau particle velocity up, sigma_xx and V/V0 must satisfy the Rankine-Hugoniot jump conditions from
// the state at rest (basis conservation), and lie on the Hugoniot of the study's alpha Murnaghan EOS at the
// measured up (basis independent: the Rayleigh-line Hugoniot of p = B0[(V0/V)^beta - 1] computed by
// verification/reference/make_reference_table.py, not a lattice sum through the pair kernel): with Option A'
// the lattice's uniaxial sigma_xx(V/V0) is designed to be that p, and a steady shock in a damped lattice ends
// on its static curve, reached along the Rayleigh line.
//
// Tolerance 1 % (issue 4). The measurement errors are far smaller: front positions are fitted over >= 10
// snapshots as the front crosses > 2 mm (a bin-level position error of ~1 um is 0.05 % of the travel); the
// plateau is an average over > 20 bins of ~35 elements each in which the lattice ringing is damped.
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"
#include "verification/shock/shock_runs.hpp"
#include "verification/table1.hpp"

#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;
constexpr double kRh = 0.01;

void rankine_hugoniot(verify::CaseContext& ctx) {
    std::vector<std::pair<double, bool>> runs;  // (speed, wall impact)
    for (double v : shock::rh_speeds(ctx.quick())) runs.push_back({v, false});
    // A block stopped by the mirror wall at 250 m/s (~9.7 GPa): the material ahead moves at -250 m/s, so this
    // also checks that speeds are measured relative to the undisturbed material.
    runs.push_back({250.0, true});
    for (const auto& [v, wall] : runs) {
        const shock::Impact& imp = wall ? shock::wall_impact(v) : shock::impact(v, ctx.quick());
        const std::string id = fmt::format("{}{:.0f}", wall ? "wall" : "v", v);
        if (imp.m.waves.size() != 1) {
            ctx.fail_with_error(fmt::format("{} m/s: expected one wave below 13 GPa, found {} ({})", v, imp.m.waves.size(),
                                            imp.m.note));
            continue;
        }
        const auto& w = imp.m.waves[0];
        const double eps = 1.0 - w.v_over_v0;
        const std::string where = fmt::format("{} m/s {}impact, {} elements, {} snapshots fitted", v, wall ? "wall " : "",
                                              imp.particles, imp.m.snapshots_used);
        if (wall)
            ctx.check(Basis::Conservation, id + "/up_wall", fmt::format("particle velocity jump behind the shock, {} m/s into a wall", v), w.up_m_s,
                      v, Tolerance::relative_to_reference(kRh), "m/s", "the wall stops the material: up = v; " + where);
        else
            ctx.check(Basis::Conservation, id + "/up_symmetric", fmt::format("target particle velocity behind the shock, {} m/s impact", v),
                      w.up_m_s, 0.5 * v, Tolerance::relative_to_reference(kRh), "m/s",
                      "equal plates: momentum conservation gives up = v/2; " + where);
        ctx.check(Basis::Conservation, id + "/mass", "compression 1 - V/V0 (measured density) vs up/Us (RH mass)", eps, w.up_m_s / w.us_m_s,
                  Tolerance::relative_to_reference(kRh), "-", "Rankine-Hugoniot mass balance from rest");
        ctx.check(Basis::Conservation, id + "/momentum", "sigma_xx behind the shock vs rho0 Us up (RH momentum)", w.sigma_xx_Pa * 1e-9,
                  analysis::rayleigh_stress(imp.rho0, w.us_m_s, w.up_m_s) * 1e-9, Tolerance::relative_to_reference(kRh), "GPa",
                  "Rankine-Hugoniot momentum balance from rest");
        // The alpha Murnaghan Hugoniot at the measured up, linearly interpolated in the table (5 m/s spacing:
        // interpolation error ~ h^2 |Us''| / 8 < 1e-6 km/s, far below the 1 % bar).
        const double us_ref = reference::interpolate("hugoniot_alpha_us", w.up_m_s * 1e-3);
        const double sigma_ref = table1::alpha.rho0 * us_ref * 1e3 * w.up_m_s * 1e-9;
        const double eps_ref = w.up_m_s * 1e-3 / us_ref;
        const std::string note = fmt::format("alpha Murnaghan Hugoniot (Table 1) at the measured up = {:.2f} m/s, "
                                             "verification/reference/ (mpmath): V/V0 = {:.5f}",
                                             w.up_m_s, 1.0 - eps_ref);
        ctx.check(Basis::Independent, id + "/us_murnaghan", "shock speed vs the alpha Murnaghan Hugoniot at the measured up",
                  w.us_m_s * 1e-3, us_ref, Tolerance::relative_to_reference(kRh), "km/s", note);
        ctx.check(Basis::Independent, id + "/sigma_murnaghan", "sigma_xx vs the alpha Murnaghan Hugoniot at the measured up",
                  w.sigma_xx_Pa * 1e-9, sigma_ref, Tolerance::relative_to_reference(kRh), "GPa", note);
        ctx.check(Basis::Independent, id + "/strain_murnaghan", "compression 1 - V/V0 vs the alpha Murnaghan Hugoniot",
                  eps, eps_ref, Tolerance::relative_to_reference(kRh), "-", note);
    }
}

} // namespace

void add_shock_rankine_hugoniot_cases(std::vector<verify::Case>& out) {
    out.push_back({"shock.rankine_hugoniot",
                   "alpha flyer impacts below 13 GPa: measured Us, up, sigma_xx, V/V0 satisfy the RH jump conditions and lie "
                   "on the alpha Murnaghan Hugoniot",
                   rankine_hugoniot, verify::Cost{.quick_s = 0.25, .full_s = 1.6}});
}

} // namespace shockdem::verification
