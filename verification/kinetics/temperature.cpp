// kinetics.isentrope: the element temperature at lambda = 0 and 1 with no heating vs Eq. 3 written out here
//   T_r = T0 exp{gamma0 [(p/B0 + 1)^(1/beta) - 1]},  B0 = K_T / beta,  from each phase's Table 1 numbers as typed
//   in verification/table1.hpp.
// kinetics.heating: a constant heating power q at frozen lambda gives dT_irr = q t / c_v(lambda) exactly.
#include "core/units.hpp"
#include "kinetics/element_history.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"
#include "verification/table1.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using units::GPa;
using units::ns;
using verify::Basis;
using verify::Tolerance;

// Same formula, same doubles, different code: only round-off separates them (a few ulp of exp and pow).
constexpr double kRoundOffRel = 1e-12;

void isentrope(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const kinetics::ElementModel model(m, thermo::KineticsOrder::First, 300.0);
    struct Leg {
        const table1::PhaseRow* phase;
        const char* name;
        double lambda0, p_from, p_to;
        const char* why;
    };
    // lambda = 0: 0 -> 12 GPa stays reverse-at-rest then frozen; lambda = 1: 14 -> 30 GPa is forward at the bound.
    const Leg legs[2] = {{&table1::alpha, "alpha", 0.0, 0.0, 12.0 * GPa, "alpha, lambda = 0, 0 -> 12 GPa"},
                         {&table1::epsilon, "epsilon", 1.0, 14.0 * GPa, 30.0 * GPa, "epsilon, lambda = 1, 14 -> 30 GPa"}};
    verify::Series model_pts{"element model", {}, {}, "markers"}, eq3_line{"Eq. 3", {}, {}, "line"};
    for (const auto& leg : legs) {
        const double t[2] = {0.0, 100.0 * ns};
        const double p[2] = {leg.p_from, leg.p_to};
        kinetics::ElementHistoryOptions o;
        o.lambda0 = leg.lambda0;
        o.dt_s = 1.0 * ns;
        const auto r = kinetics::integrate_element_history(model, t, p, o);
        double worst = 0.0, T_end = 0.0, ref_end = 0.0, lambda_drift = 0.0;
        for (const auto& s : r.samples) {
            const double ref = leg.phase->isentrope_T(s.p_Pa, 300.0);
            worst = std::max(worst, std::abs(s.T_K - ref) / ref);
            lambda_drift = std::max(lambda_drift, std::abs(s.lambda - leg.lambda0));
            T_end = s.T_K;
            ref_end = ref;
            model_pts.x.push_back(s.p_Pa / GPa);
            model_pts.y.push_back(s.T_K);
        }
        for (double pp = leg.p_from; pp <= leg.p_to + 1.0; pp += 0.5 * GPa) {
            eq3_line.x.push_back(pp / GPa);
            eq3_line.y.push_back(leg.phase->isentrope_T(pp, 300.0));
        }
        const std::string n = leg.name;
        ctx.check(Basis::Analytic, "T_end_" + n, fmt::format("T at {} GPa, {}", leg.p_to / GPa, leg.why), T_end, ref_end,
                  Tolerance::relative_to_reference(kRoundOffRel), "K", "Eq. 3 with Table 1 values");
        ctx.check(Basis::Analytic, "T_max_rel_error_" + n, fmt::format("max relative |T - Eq. 3| over the path, {}", leg.why), worst, 0.0,
                  Tolerance::absolute(kRoundOffRel), "", "every mechanical step of 1 ns");
        ctx.check(Basis::Analytic, "lambda_unchanged_" + n, fmt::format("max |lambda - lambda0| along the path, {}", leg.why), lambda_drift, 0.0,
                  Tolerance::absolute(0.0), "", "kinetics at rest: the skip path leaves lambda exactly unchanged");
    }
    ctx.figure({"kinetics_isentrope", "element temperature vs Eq. 3", "p (GPa)", "T (K)", {eq3_line, model_pts},
                "alpha (lambda = 0) below 12 GPa, epsilon (lambda = 1) above 14 GPa."});
}

void heating(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    const kinetics::ElementModel model(m, thermo::KineticsOrder::First, 300.0);
    const double q = 1.0e11;  // W/kg: 22.6 K in 100 ns, enough to see, not enough to cross dG_f at 11 GPa
    const double lambda = 0.5;
    const double t[2] = {0.0, 100.0 * ns};
    const double p[2] = {11.0 * GPa, 11.0 * GPa};
    kinetics::ElementHistoryOptions o;
    o.lambda0 = lambda;
    o.heating_W_kg = q;
    o.dt_s = 0.3 * ns;
    const auto r = kinetics::integrate_element_history(model, t, p, o);
    // c_v(0.5) by the mass-average rule, from Table 1 directly.
    const double cv = 0.5 * (table1::alpha.cv + table1::epsilon.cv);
    double worst = 0.0, lambda_drift = 0.0;
    bool frozen = true;
    for (const auto& s : r.samples) {
        const double ref = q * s.t_s / cv;
        if (ref > 0) worst = std::max(worst, std::abs(s.dT_irr_K - ref) / ref);
        lambda_drift = std::max(lambda_drift, std::abs(s.lambda - lambda));
        frozen = frozen && s.branch == kinetics::Branch::Frozen;
    }
    const auto& last = r.samples.back();
    // BDF integrates a constant right-hand side exactly (y linear in t is in every BDF order's null space of
    // the truncation error); what is left is round-off accumulated over ~330 steps: 1e-10 relative.
    ctx.check(Basis::Analytic, "dT_end", "dT_irr after 100 ns at q = 1e11 W/kg, lambda = 0.5", last.dT_irr_K, q * last.t_s / cv,
              Tolerance::relative_to_reference(1e-10), "K", "q t / c_v(lambda), c_v mass-averaged (Table 1)");
    ctx.check(Basis::Analytic, "dT_max_rel_error", "max relative |dT_irr - q t / c_v| over all steps", worst, 0.0, Tolerance::absolute(1e-10), "",
              "every mechanical step of 0.3 ns");
    ctx.check(Basis::Analytic, "lambda_frozen", "max |lambda - 0.5| while heated between the thresholds", lambda_drift, 0.0,
              Tolerance::absolute(0.0), "", fmt::format("branch stayed frozen: {}", frozen ? "yes" : "NO"));
    ctx.check(Basis::Analytic, "stayed_frozen", "all samples on the frozen branch (1 = yes)", frozen ? 1.0 : 0.0, 1.0, Tolerance::absolute(0.0),
              "", "dG at 11 GPa rises with T but stays below dG_f over 22.6 K");
}

} // namespace

void add_kinetics_temperature_cases(std::vector<verify::Case>& out) {
    out.push_back({"kinetics.isentrope", "element temperature at lambda = 0 and 1 vs Eq. 3", isentrope,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
    out.push_back({"kinetics.heating", "constant heating power: dT_irr = q t / c_v", heating,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
