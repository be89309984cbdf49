// kinetics.ramp: branch switching times found by CVODE root finding vs the independent implementation
// (verification/reference/make_reference_table.py: Eqs. 3 and 8-10, the mass-average mixture rule of
// docs/model.md §2 and the first-order closed form of Eq. 11, with its own root finder), for a load-unload ramp
// from T0 = 300 K:
//   p(t) = 5 GPa + 0.5 GPa/ns t up to 16 GPa (t = 22 ns), then down at 0.5 GPa/ns to 0 GPa (t = 54 ns).
// First-order kinetics, d = 9 um (tau = 9 ns), default tolerances. Three switches:
//   onset   frozen -> forward, lambda = 0:   dG(p, T_r,alpha(p)) = dG_f
//   end     forward -> frozen on unloading:  dG(p(t), T_r(p(t), lambda(t))) = dG_f, lambda(t) = 1 - exp(-(t - t_on)/tau)
//   reverse frozen -> reverse, lambda frozen: dG(p(t), T_r(p(t), lambda_end)) = dG_b
// Nothing of the reference goes through the model's driving_force or the code's threshold solvers.
#include "core/units.hpp"
#include "kinetics/element_history.hpp"
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace shockdem::verification {
namespace {

using units::GPa;
using units::ns;
using verify::Basis;
using verify::Tolerance;

constexpr double kP0 = 5.0 * GPa, kRate = 0.5 * GPa / ns, kPeak = 16.0 * GPa;
constexpr double kTPeak = (kPeak - kP0) / kRate, kTEnd = kTPeak + kPeak / kRate;

const kinetics::BranchEvent& find_event(const std::vector<kinetics::BranchEvent>& ev, kinetics::Branch from,
                                        kinetics::Branch to) {
    for (const auto& e : ev)
        if (e.from == from && e.to == to && !e.bound) return e;
    throw std::runtime_error(fmt::format("no {} -> {} switch in the ramp", kinetics::branch_name(from), kinetics::branch_name(to)));
}

// The global error of CVODE's lambda at the default tolerances, C x rtol with C = 10 fixed a priori (first
// order contracts errors at rate 1/tau; kinetics.closed_form_first checks the same bound).
constexpr double kLambdaBound = 10.0;
// CVODE locates a root to ~100 u (|t| + |h|) ~ 1e-13 relative; the table is good to 15 digits: 1e-9 relative
// is margin for round-off in dG near the root.
constexpr double kRootRel = 1e-9;
constexpr const char* kReference = "verification/reference/make_reference_table.py (mpmath)";

void run(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    // The reference table was made for this ramp; a different one here would compare unlike things.
    const auto differs = [](double a, double b) { return std::abs(a - b) > 1e-12 * std::abs(b); };
    if (differs(reference::value("ramp_p0"), kP0 / GPa) || differs(reference::value("ramp_rate"), kRate / (GPa / ns)) ||
        differs(reference::value("ramp_peak"), kPeak / GPa))
        throw std::runtime_error("kinetics.ramp: the reference table's ramp differs from this case's");
    const kinetics::ElementModel model(m, thermo::KineticsOrder::First, 300.0);
    const double d = 9.0e-6;
    const double t[3] = {0.0, kTPeak, kTEnd};
    const double p[3] = {kP0, kPeak, 0.0};
    kinetics::ElementHistoryOptions o;
    o.diameter_m = d;
    o.dt_s = 0.3 * ns;  // a DEM-like mechanical step; the switches fall inside steps
    const auto r = kinetics::integrate_element_history(model, t, p, o);
    const double lambda_error = kLambdaBound * o.settings.rtol;

    // Onset: before it lambda = 0 and dT_irr = 0, so T is the alpha isentrope of Eq. 3 through 300 K; the root
    // function is exact there (constant state).
    const auto& on = find_event(r.events, kinetics::Branch::Frozen, kinetics::Branch::Forward);
    const double t_on = reference::value("ramp_onset_time");
    ctx.check(Basis::Independent, "onset_time", "time of frozen -> forward on loading (the engine's root location)", on.t_s / ns, t_on,
              Tolerance::relative_to_reference(kRootRel), "ns",
              fmt::format("{}: dG = dG_f on the alpha isentrope at {:.6f} GPa", kReference,
                          reference::value("ramp_onset_pressure")));

    // End of forward transformation on unloading. An error e in CVODE's lambda moves the root by dt_end/de
    // (from the table, mpmath derivatives of its own dG): tolerance |dt_end/de| C rtol + the root margin.
    const auto& end = find_event(r.events, kinetics::Branch::Forward, kinetics::Branch::Frozen);
    const double t_end = reference::value("ramp_forward_end_time");
    ctx.check(Basis::Independent, "forward_end_time", "time of forward -> frozen on unloading (the engine's root location)", end.t_s / ns,
              t_end, Tolerance::absolute(std::abs(reference::value("ramp_dt_end_de")) * lambda_error + kRootRel * t_end),
              "ns",
              fmt::format("{}: root with lambda(t) in closed form; sensitivity {:.4g} ns per unit lambda error, lambda "
                          "error <= {:.0f} rtol",
                          kReference, reference::value("ramp_dt_end_de"), kLambdaBound));
    ctx.check(Basis::Independent, "lambda_at_forward_end", "lambda when the forward branch ends",
              end.lambda, reference::value("ramp_lambda_at_forward_end"),
              Tolerance::absolute(std::abs(reference::value("ramp_dlambda_end_de")) * lambda_error + 1e-9), "",
              fmt::format("{}: closed form at the reference end time; {:.0f} rtol times d lambda_end / de", kReference,
                          kLambdaBound));

    // Reverse onset: lambda frozen at its value when the forward branch ended; the table's dt_rev/de carries
    // the error of that frozen lambda through both roots.
    const auto& rev = find_event(r.events, kinetics::Branch::Frozen, kinetics::Branch::Reverse);
    const double t_rev = reference::value("ramp_reverse_onset_time");
    ctx.check(Basis::Independent, "reverse_onset_time", "time of frozen -> reverse on unloading (the engine's root location)", rev.t_s / ns,
              t_rev, Tolerance::absolute(std::abs(reference::value("ramp_dt_rev_de")) * lambda_error + kRootRel * t_rev), "ns",
              fmt::format("{}: dG = dG_b at the frozen lambda; CVODE's frozen lambda {:.7f}", kReference, end.lambda));
    const double lf = end.lambda;
    ctx.report("reverse_onset_pressure", "pressure at which reverse transformation starts in this ramp", rev.p_Pa / GPa,
               study::p_reverse_GPa, "GPa",
               fmt::format("study's 9.80 GPa is a 300 K statement; here T = {:.1f} K and lambda = {:.3f} at the switch",
                           model.temperature(rev.p_Pa, lf, 0.0), lf));

    verify::Series loop{"lambda(p)", {}, {}, "line"};
    for (const auto& s : r.samples) {
        loop.x.push_back(s.p_Pa / GPa);
        loop.y.push_back(s.lambda);
    }
    ctx.figure({"kinetics_ramp", "lambda(p) through a 0.5 GPa/ns load-unload ramp (first order, d = 9 um)", "p (GPa)",
                "lambda", {loop}, "Forward above dG_f, frozen between thresholds, reverse below dG_b."});
}

} // namespace

void add_kinetics_ramp_cases(std::vector<verify::Case>& out) {
    out.push_back({"kinetics.ramp", "branch switch times on a load-unload ramp: CVODE root finding vs GSL", run,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
