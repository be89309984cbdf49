// kinetics.closed_form: CVODE lambda(t) at constant p above the forward threshold vs the closed forms of Eq. 11,
//   first order  lambda(t) = 1 - (1 - lambda0) exp(-t/tau)
//   second order lambda(t) = 1 / (1 + (1 - lambda0)/lambda0 exp(-t/tau))   (logistic)
// at three tolerances, with the error's scaling in the tolerance. Element: d = 9 um (tau = 9 ns), p = 20 GPa
// held for 10 tau, mechanical steps of tau/2 (so CVODE's own error control, not the step, sets the step size).
#include "core/units.hpp"
#include "kinetics/element_history.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using units::GPa;
using verify::Tolerance;

double closed_form(thermo::KineticsOrder order, double lambda0, double t_over_tau) {
    if (order == thermo::KineticsOrder::First) return 1.0 - (1.0 - lambda0) * std::exp(-t_over_tau);
    return 1.0 / (1.0 + (1.0 - lambda0) / lambda0 * std::exp(-t_over_tau));
}

// Max |lambda - closed form| over the samples at the end of every mechanical step.
struct SweepPoint {
    double max_error = 0.0;
    long internal_steps = 0;
};

SweepPoint max_error(thermo::KineticsOrder order, double rtol, verify::Series* curve) {
    const kinetics::ElementModel model(study_iron().material, order, 300.0);
    const double d = 9.0e-6, tau = model.relaxation_time(d);
    const double t[2] = {0.0, 10.0 * tau};
    const double p[2] = {20.0 * GPa, 20.0 * GPa};
    kinetics::ElementHistoryOptions o;
    o.diameter_m = d;
    o.dt_s = 0.5 * tau;
    o.settings.rtol = rtol;
    o.settings.atol_lambda = rtol * 1e-3;  // the engine's default ratio (kinetics_settings.hpp)
    o.settings.atol_dT_K = rtol;
    const auto r = kinetics::integrate_element_history(model, t, p, o);
    const double lambda0 = model.bounds().initial;
    double err = 0.0;
    for (const auto& s : r.samples) {
        const double ref = closed_form(order, lambda0, s.t_s / tau);
        err = std::max(err, std::abs(s.lambda - ref));
        if (curve) {
            curve->x.push_back(s.t_s / tau);
            curve->y.push_back(s.lambda);
        }
        if (s.branch != kinetics::Branch::Forward)
            throw std::runtime_error(fmt::format("element left the forward branch at t = {} ns", s.t_s * 1e9));
    }
    return {err, r.stats.internal_steps};
}

void run(verify::CaseContext& ctx, thermo::KineticsOrder order) {
    const char* name = order == thermo::KineticsOrder::First ? "first" : "second";
    const double tols[3] = {1e-4, 1e-6, 1e-8};
    double err[3];
    verify::Series curve{fmt::format("CVODE, {} order, rtol 1e-6", name), {}, {}, "markers"};
    for (int k = 0; k < 3; ++k) {
        const auto sp = max_error(order, tols[k], k == 1 ? &curve : nullptr);
        err[k] = sp.max_error;
        // Bound: CVODE keeps each internal step's estimated local error below rtol |lambda| + atol (lambda <= 1).
        // On the forward branch errors do not grow (first order: Jacobian -1/tau contracts them; logistic: the
        // relative error r = dlambda/lambda obeys r' = -lambda r / tau), so the global error is at most the sum
        // of the local ones: n_steps (rtol + atol).
        const double atol = tols[k] * 1e-3;
        ctx.check(fmt::format("max_error_rtol_{:.0e}", tols[k]),
                  fmt::format("max |lambda - closed form| over 10 tau, {} order, rtol {:.0e}", name, tols[k]), err[k], 0.0,
                  Tolerance::absolute(static_cast<double>(sp.internal_steps) * (tols[k] + atol)), "",
                  fmt::format("closed form of Eq. 11 at 20 GPa; bound = {} internal steps x (rtol + atol)", sp.internal_steps));
        ctx.report(fmt::format("error_over_rtol_{:.0e}", tols[k]), fmt::format("max error / rtol, {} order", name),
                   err[k] / tols[k], 1.0, "",
                   "how many local tolerances the global error is; 1 would be a solver that meets rtol globally");
    }
    // Scaling: observed order of the error in the tolerance between rtol 1e-4 and 1e-8. CVODE's error is
    // proportional to the tolerance in the asymptotic regime (slope 1); +-0.5 allows for the order and step
    // selection changing with the tolerance.
    const double slope = std::log10(err[0] / err[2]) / std::log10(tols[0] / tols[2]);
    ctx.check("error_slope", fmt::format("d log(error) / d log(rtol), {} order", name), slope, 1.0, Tolerance::absolute(0.5), "",
              fmt::format("errors {:.3g}, {:.3g}, {:.3g} at rtol 1e-4, 1e-6, 1e-8", err[0], err[1], err[2]));
    verify::Series exact{"closed form", {}, {}, "line"};
    const double l0 = kinetics::LambdaBounds::for_order(order).initial;
    for (int i = 0; i <= 200; ++i) {
        exact.x.push_back(i * 0.05);
        exact.y.push_back(closed_form(order, l0, i * 0.05));
    }
    ctx.figure({fmt::format("kinetics_closed_form_{}", name), fmt::format("lambda(t) at 20 GPa, {} order", name), "t / tau",
                "lambda", {exact, curve}, "CVODE (markers, mechanical steps of tau/2) on the closed form of Eq. 11 (line)."});
}

} // namespace

void add_kinetics_closed_form_cases(std::vector<verify::Case>& out) {
    out.push_back({"kinetics.closed_form_first", "first-order kinetics at constant p vs closed form, 3 tolerances",
                   [](verify::CaseContext& c) { run(c, thermo::KineticsOrder::First); }});
    out.push_back({"kinetics.closed_form_second", "second-order (logistic) kinetics at constant p vs closed form, 3 tolerances",
                   [](verify::CaseContext& c) { run(c, thermo::KineticsOrder::Second); }});
}

} // namespace shockdem::verification
