// transition.branch_steps: the coupled flyer plate at 1000 m/s (two waves) with the kinetics engine's two ways of
// integrating a transforming element: the default (each step that stays on one branch in the closed form of
// Eq. 11, kinetics/branch_solution.hpp; CVODE only where a switch or bound is located) against CVODE on every step
// (`[transition] branch_steps = "cvode"`). Two implementations of the same ODEs inside the same DEM: the waves
// they produce must agree to the integrator's own accuracy.
#include "verification/registry.hpp"
#include "verification/transition/transition_runs.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

// A priori: CVODE keeps each internal step's local error below rtol |y| + atol (rtol 1e-6), and Eq. 11 contracts
// errors, so an element's lambda differs by at most ~10 rtol per relaxation time it spends transforming: ~1e-4
// over the ~10 tau of the run. The wave states are averages over thousands of such elements and depend linearly
// on lambda through the volume change (~4 % at full transformation), so they may differ by ~1e-4 relative; 1e-3
// leaves a factor 10 for elements at the threshold, where a lambda difference of that size can move the step at
// which an element switches branch by one.
constexpr double kRel = 1.0e-3;

void run(verify::CaseContext& ctx) {
    const bool quick = ctx.quick();
    const auto& a = transition::impact(1000.0, quick);
    const auto& b = transition::impact(1000.0, quick, {"transition.branch_steps=cvode"});
    if (a.m.waves.size() != 2 || b.m.waves.size() != 2)
        throw std::runtime_error(fmt::format("expected two waves in both runs, got {} and {}", a.m.waves.size(),
                                             b.m.waves.size()));
    const char* labels[2] = {"P1 (shock)", "P2 (transformation wave)"};
    for (int w = 0; w < 2; ++w) {
        const auto& wa = a.m.waves[w];
        const auto& wb = b.m.waves[w];
        const std::string id = w == 0 ? "P1" : "P2";
        ctx.check(Basis::Independent, id + "_sigma_xx", fmt::format("{} sigma_xx: closed-form branch steps vs CVODE", labels[w]),
                  wa.sigma_xx_Pa * 1e-9, wb.sigma_xx_Pa * 1e-9, Tolerance::relative_to_reference(kRel), "GPa",
                  "same DEM, kinetics integrated by CVODE on every step");
        ctx.check(Basis::Independent, id + "_Us", fmt::format("{} wave speed: closed-form branch steps vs CVODE", labels[w]),
                  wa.us_m_s * 1e-3, wb.us_m_s * 1e-3, Tolerance::relative_to_reference(kRel), "km/s",
                  "same DEM, kinetics integrated by CVODE on every step");
    }
    ctx.check(Basis::Independent, "transformed_fraction", "epsilon mass fraction at the end: closed-form branch steps vs CVODE",
              a.transformed_fraction, b.transformed_fraction, Tolerance::absolute(kRel), "",
              "same DEM, kinetics integrated by CVODE on every step");
}

} // namespace

void add_transition_branch_steps_cases(std::vector<verify::Case>& out) {
    out.push_back({"transition.branch_steps", "flyer plate at 1000 m/s: closed-form branch steps vs CVODE on every step",
                   [](verify::CaseContext& c) { run(c); }, verify::Cost{.quick_s = 1.4, .full_s = 4.5}});
}

} // namespace shockdem::verification
