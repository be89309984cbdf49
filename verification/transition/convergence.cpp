// transition.convergence: the Hugoniot quantities of the coupled flyer impact (1000 m/s, two waves) at the two
// finest resolutions of each sweep, Courant 0.1 -> 0.05 (d = 9 um) and d = 9 -> 4.5 um (Courant 0.1, tau fixed at
// 9 ns so the model is the same in every run), through run::convergence_study (`shockdem converge`).
//
// Tolerance 1 % between the two finest runs (the requirement), on the final state behind all waves (the
// Hugoniot table's up, sigma_xx, V/V0 and Rayleigh-line Us) and, at full size, on both wave speeds. Not checked
// here: the P1 plateau amplitude, which converges at about first order (12.65 -> 12.78 GPa, 1.04 %, from 9 to
// 4.5 um; docs/convergence.md) and whose discretisation error transition.shock_threshold bounds; and the P2 speed
// at the quick size, whose front fit over 0.45 us resolves it only to ~1 % (1.2 % seen between 9 and 4.5 um).
#include "run/convergence.hpp"
#include "run/runner.hpp"
#include "verification/registry.hpp"
#include "verification/transition/transition_runs.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

void convergence(verify::CaseContext& ctx) {
    run::ConvergenceOptions opt;
    if (ctx.quick()) opt.overrides = run::quick_plate_overrides();
    opt.impact_speed_m_s = 1000.0;
    opt.courants = {0.1, 0.05};
    opt.diameters_m = {9e-6, 4.5e-6};
    opt.tau_scaled = false;
    opt.tau_fixed = true;
    const run::ConvergenceStudy st = run::convergence_study(transition::flyer_plate_deck(), opt);
    std::vector<std::string> checked = {"up_km_s", "sigma_xx_GPa", "v_over_v0", "us_km_s"};
    if (!ctx.quick()) checked.insert(checked.end(), {"w1_us_km_s", "w2_us_km_s"});
    for (const auto& sw : st.sweeps) {
        const std::string sweep = std::string(run::sweep_name(sw.kind));
        if (sw.values.size() != 2) {
            ctx.fail_with_error(fmt::format("{} sweep: expected 2 runs, got {}", sweep, sw.values.size()));
            continue;
        }
        for (std::size_t q = 0; q < st.quantities.size(); ++q) {
            const auto& name = st.quantities[q].name;
            if (std::find(checked.begin(), checked.end(), name) == checked.end()) continue;
            const double coarse = sw.values[0][q], fine = sw.values[1][q];
            const double k = st.quantities[q].display;
            ctx.check(verify::Basis::Convergence, fmt::format("{}/{}", sweep, name),
                      fmt::format("{} at the finer {} vs the coarser (two finest, tau fixed)", name,
                                  sw.kind == run::SweepKind::Courant ? "Courant number 0.05" : "diameter 4.5 um"),
                      coarse * k, fine * k, verify::Tolerance::relative_to_reference(0.01), "",
                      fmt::format("{} = {} -> {}; the finer run is the reference", sweep,
                                  sw.kind == run::SweepKind::Courant ? "0.1 -> 0.05" : "9 um -> 4.5 um",
                                  ctx.quick() ? "quick plates" : "the study's plates"));
        }
    }
}

} // namespace

void add_transition_convergence_cases(std::vector<verify::Case>& out) {
    out.push_back({"transition.convergence", "Hugoniot quantities at the two finest resolutions (tau fixed)", convergence});
}

} // namespace shockdem::verification
