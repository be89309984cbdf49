// kinetics.ramp: branch switching times found by CVODE root finding vs roots of dG(p(t), T(t)) = threshold
// solved independently with GSL (Brent), for a load-unload ramp from T0 = 300 K:
//   p(t) = 5 GPa + 0.5 GPa/ns t up to 16 GPa (t = 22 ns), then down at 0.5 GPa/ns to 0 GPa (t = 54 ns).
// First-order kinetics, d = 9 um (tau = 9 ns), default tolerances. Three switches:
//   onset   frozen -> forward, lambda = 0:   dG(p, T_r,alpha(p)) = dG_f (thermo::threshold_pressure_isentrope)
//   end     forward -> frozen on unloading:  dG(p(t), T(p(t), lambda(t))) = dG_f, lambda(t) in closed form
//   reverse frozen -> reverse, lambda frozen: dG(p(t), T(p(t), lambda_frozen)) = dG_b
#include "core/units.hpp"
#include "kinetics/element_history.hpp"
#include "numerics/brent_root.hpp"
#include "thermo/phase_boundary.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"

#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace shockdem::verification {
namespace {

using units::GPa;
using units::ns;
using verify::Tolerance;

constexpr double kP0 = 5.0 * GPa, kRate = 0.5 * GPa / ns, kPeak = 16.0 * GPa;
constexpr double kTPeak = (kPeak - kP0) / kRate, kTEnd = kTPeak + kPeak / kRate;

double p_of_t(double t) { return t <= kTPeak ? kP0 + kRate * t : kPeak - kRate * (t - kTPeak); }

const kinetics::BranchEvent& find_event(const std::vector<kinetics::BranchEvent>& ev, kinetics::Branch from,
                                        kinetics::Branch to) {
    for (const auto& e : ev)
        if (e.from == from && e.to == to && !e.bound) return e;
    throw std::runtime_error(fmt::format("no {} -> {} switch in the ramp", kinetics::branch_name(from), kinetics::branch_name(to)));
}

double root_in_time(const std::function<double(double)>& g, double lo, double hi, const char* what) {
    if (auto t = numerics::brent_root(g, lo, hi, {0.0, 1e-14, 200})) return *t;
    throw std::runtime_error(fmt::format("GSL found no {} time in [{}, {}] ns", what, lo / ns, hi / ns));
}

void run(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const kinetics::ElementModel model(m, thermo::KineticsOrder::First, 300.0);
    const double d = 9.0e-6, tau = model.relaxation_time(d);
    const double t[3] = {0.0, kTPeak, kTEnd};
    const double p[3] = {kP0, kPeak, 0.0};
    kinetics::ElementHistoryOptions o;
    o.diameter_m = d;
    o.dt_s = 0.3 * ns;  // a DEM-like mechanical step; the switches fall inside steps
    const auto r = kinetics::integrate_element_history(model, t, p, o);

    // Onset: before it lambda = 0 and dT_irr = 0, so T is the alpha isentrope of Eq. 3 through 300 K.
    const auto& on = find_event(r.events, kinetics::Branch::Frozen, kinetics::Branch::Forward);
    const double p_on = thermo::threshold_pressure_isentrope(m, m.thresholds.dG_forward_J_kg, m.parent);
    const double t_on = (p_on - kP0) / kRate;
    // Tolerance: CVODE locates a root to 100 u (|t| + |h|) ~ 1e-13 relative, Brent to 1e-14 relative in p; the
    // root function is exact here (constant state), so 1e-9 relative is margin for round-off in dG only.
    ctx.check("onset_time", "time of frozen -> forward on loading (CVODE root vs GSL)", on.t_s / ns, t_on / ns,
              Tolerance::relative_to_reference(1e-9), "ns", fmt::format("GSL: dG = dG_f on the alpha isentrope at {:.6f} GPa", p_on / GPa));

    // End of forward transformation on unloading: lambda(t) = 1 - exp(-(t - t_on)/tau) from the GSL onset.
    const auto& end = find_event(r.events, kinetics::Branch::Forward, kinetics::Branch::Frozen);
    const auto lambda_cf = [&](double tt) { return 1.0 - std::exp(-(tt - t_on) / tau); };
    const auto g_end = [&](double tt) { return model.driving_force(p_of_t(tt), lambda_cf(tt), 0.0) - model.dG_forward(); };
    const double t_end = root_in_time(g_end, kTPeak, kTEnd, "forward-end");
    // Tolerance from the integration error: lambda is known to ~10 rtol, and an error dl moves the root by
    // |dg/dlambda| dl / |dg/dt| (both by central differences here), plus the 1e-9 relative root margin above.
    const double h = 1e-6;
    const double dg_dl = (model.driving_force(p_of_t(t_end), lambda_cf(t_end) + h, 0.0) -
                          model.driving_force(p_of_t(t_end), lambda_cf(t_end) - h, 0.0)) / (2 * h);
    const double dg_dt = (g_end(t_end + 1e-12) - g_end(t_end - 1e-12)) / 2e-12;
    const double tol_end = 10.0 * o.settings.rtol * std::abs(dg_dl / dg_dt) + 1e-9 * t_end;
    ctx.check("forward_end_time", "time of forward -> frozen on unloading (CVODE root vs GSL)", end.t_s / ns, t_end / ns,
              Tolerance::absolute(tol_end / ns), "ns",
              fmt::format("GSL root with lambda(t) in closed form; lambda = {:.6f} there", lambda_cf(t_end)));
    ctx.check("lambda_at_forward_end", "lambda when the forward branch ends vs closed form", end.lambda, lambda_cf(t_end),
              Tolerance::absolute(10.0 * o.settings.rtol + std::abs((end.t_s - t_end) / tau)), "",
              "10 rtol, plus the slope times the root-time difference");

    // Reverse onset: lambda frozen at its value when the forward branch ended.
    const auto& rev = find_event(r.events, kinetics::Branch::Frozen, kinetics::Branch::Reverse);
    const double lf = end.lambda;
    const auto g_rev = [&](double tt) { return model.driving_force(p_of_t(tt), lf, 0.0) - model.dG_reverse(); };
    const double t_rev = root_in_time(g_rev, end.t_s, kTEnd, "reverse-onset");
    ctx.check("reverse_onset_time", "time of frozen -> reverse on unloading (CVODE root vs GSL)", rev.t_s / ns, t_rev / ns,
              Tolerance::relative_to_reference(1e-9), "ns",
              fmt::format("GSL: dG = dG_b at lambda = {:.6f} (frozen), p = {:.6f} GPa", lf, p_of_t(t_rev) / GPa));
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
    out.push_back({"kinetics.ramp", "branch switch times on a load-unload ramp: CVODE root finding vs GSL", run});
}

} // namespace shockdem::verification
