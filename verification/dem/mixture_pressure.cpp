// dem.mixture_pressure: mechanics and thermodynamics agree on the pressure for every epsilon mass fraction
// lambda (spec §1 req. 2 and 3). The lambda stack of the bond law is built to meet this target, so every row
// here is a design checked against its own calibration target (basis consistency). A perfect lattice of mixture lambda (every pair at lam = lambda, rest length
// from dem::rest_radius_ratio), strained uniaxially along x from ITS OWN rest state to the specific volume
// V = (V/V0alpha) V0alpha, has sigma_xx (lattice sum through the pair kernel, dem/lattice_response.hpp) equal to
// the mixture pressure p_mix(V, lambda) of the common-pressure mixture (1 - lambda) V_alpha(p) + lambda V_eps(p)
// = V, in the bond law's calibration orientation. The reference is solved here with its own Brent root finder
// on Murnaghan volumes typed from Table 1 (verification/table1.hpp; not thermo::mixture_pressure, not the bond law). Off-node lambdas
// (0.1, 0.3, 0.6) test the law's interpolation between its lambda tables.
// Also: each lambda lattice at rest is stress free and at zero mixture pressure; and (REPORT) what the study's
// Eq. 12 radius would give instead.
#include "dem/lattice_response.hpp"
#include "core/error.hpp"
#include "numerics/brent_root.hpp"
#include "thermo/mixture.hpp"
#include "verification/dem/dem_cases_common.hpp"
#include "verification/registry.hpp"
#include "verification/table1.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;
using namespace dem_cases;
constexpr double GPa = 1e9;

using table1::alpha;
using table1::epsilon;

// p with (1 - lam) V_alpha(p) + lam V_eps(p) = V (mass fractions at a common pressure), by bracketed Brent.
double reference_mixture_pressure(double V, double lam) {
    const auto f = [&](double p) { return (1.0 - lam) * alpha.volume(p) + lam * epsilon.volume(p) - V; };
    // From deep tension (-0.9 of the smaller B0: both volumes finite, ~1.7 V0) to 300 GPa: brackets every V here.
    const double lo = -0.9 * std::min(alpha.B0(), epsilon.B0()), hi = 300e9;
    const auto root = numerics::brent_root(f, lo, hi, {1e-4, 1e-14, 300});
    if (!root) throw SolverError(fmt::format("dem.mixture_pressure: V = {} not bracketed", V));
    return *root;
}

void run_mixture_pressure(verify::CaseContext& ctx) {
    const auto m = iron_bond_material();
    const double V0a = alpha.V0();
    // 0.5 % is the requirement, the same bar as the pure phases' calibration (spec §1 req. 1); by
    // construction the agreement is the law's lambda interpolation error (<= 6e-6 at 30 deg, <= 3e-5 at 0 deg,
    // bond_law.hpp BondLawParams). Where the
    // reference is ~0 (the rest state) a relative bar is meaningless: 1e-4 GPa absolute (~1e-5 of the 10 GPa
    // scale of these rows).
    const auto rel = Tolerance::relative_to_reference(5e-3);
    const auto abs0 = Tolerance::absolute(1e-4);
    const double lambdas[] = {0.0, 0.1, 0.25, 0.3, 0.5, 0.6, 0.75, 1.0};
    for (double angle : {30.0, 0.0}) {
        const auto law = dem::make_bond_law(dem_cases::law(dem::BondLawKind::UniaxialTabulated, angle), m);
        for (double lam : lambdas) {
            for (double v : {1.0, 0.9, 0.8}) {
                const auto st = dem::uniaxial_lattice_stress_from_rest(law, m, angle, v, lam);
                const double ref = reference_mixture_pressure(v * V0a, lam);
                ctx.check(Basis::Consistency, fmt::format("A1_{:.0f}deg_lam{:.2f}_V{:.2f}", angle, lam, v),
                          fmt::format("Option A' ({:.0f} deg), lambda = {:.2f}, uniaxial from its rest state to V/V0alpha = "
                                      "{:.2f}: sigma_xx",
                                      angle, lam, v),
                          st.sxx / GPa, ref / GPa, std::abs(ref) < 1e-3 * GPa ? abs0 : rel, "GPa",
                          "p_mix: (1 - lambda) V_alpha(p) + lambda V_eps(p) = V, Brent on Table 1 Murnaghan");
            }
        }
    }
    // Option A: isotropic compression of the lambda lattice from its rest state; mean stress = p_mix.
    const auto lawA = dem::make_bond_law(dem_cases::law(dem::BondLawKind::HydrostaticMurnaghan), m);
    for (double lam : {0.3, 0.5}) {
        for (double v : {0.9, 0.8}) {
            const double c = dem::rest_radius_ratio(m, lam), f = std::sqrt(v);
            const auto st = dem::homogeneous_lattice_stress(lawA, 30.0, f, 0.0, 0.0, f, lam, c);
            ctx.check(Basis::Consistency, fmt::format("A_iso_lam{:.2f}_V{:.2f}", lam, v),
                      fmt::format("Option A, lambda = {:.2f}, isotropic to V/V0alpha = {:.2f}: mean stress", lam, v),
                      0.5 * (st.sxx + st.syy) / GPa, reference_mixture_pressure(v * V0a, lam) / GPa, rel, "GPa",
                      "p_mix (Brent, Table 1)");
        }
    }
    // Rest state of each lambda lattice: all bonds at l0 = 2 r0 rest_radius_ratio; no stress, and the element
    // pressure the thermodynamics reads at that J (thermo::mixture_pressure, as dem/diagnostics.hpp does) is 0.
    const auto law30 = dem::make_bond_law(dem_cases::law(dem::BondLawKind::UniaxialTabulated, 30.0), m);
    for (double lam : lambdas) {
        const double c = dem::rest_radius_ratio(m, lam);
        const auto st = dem::uniaxial_lattice_stress_from_rest(law30, m, 30.0, c * c, lam);
        ctx.check(Basis::Consistency, fmt::format("rest_sxx_lam{:.2f}", lam), fmt::format("lambda = {:.2f} lattice at rest: sigma_xx", lam),
                  st.sxx / GPa, 0.0, abs0, "GPa", "all bonds at their rest length");
        ctx.check(Basis::Consistency, fmt::format("rest_syy_lam{:.2f}", lam), fmt::format("lambda = {:.2f} lattice at rest: sigma_yy", lam),
                  st.syy / GPa, 0.0, abs0, "GPa", "all bonds at their rest length");
        const auto pr = thermo::mixture_pressure(m.parent, *m.product, st.J * m.parent.V0_m3_kg, lam);
        ctx.check(Basis::Consistency, fmt::format("rest_pmix_lam{:.2f}", lam),
                  fmt::format("lambda = {:.2f} lattice at rest: mixture pressure at its J", lam), pr.p_Pa / GPa, 0.0, abs0,
                  "GPa", "rest area = V0mix(lambda) / V0alpha, the mixture's zero-pressure volume");
    }
    // The study's Eq. 12 radius at lambda = 0.5, for comparison.
    const double lam = 0.5;
    const double r_rule = dem::rest_radius_ratio(m, lam), r12 = dem::study_eq12_radius_ratio(m, lam);
    ctx.report("eq12_radius_0.50", "rest radius ratio r/r0 at lambda = 0.5: rule used (mass fraction) vs Eq. 12",
               r_rule, r12, "-",
               fmt::format("relative difference {:.4f} %; Eq. 12 is exact if lambda were a VOLUME fraction, the model's "
                           "lambda is a MASS fraction, so r/r0 = sqrt(V0mix / V0alpha) (dem::rest_radius_ratio)",
                           100.0 * (r_rule / r12 - 1.0)));
    ctx.report("eq12_rest_pressure_0.50", "mixture pressure of a lambda = 0.5 lattice at rest with Eq. 12 radii",
               reference_mixture_pressure(r12 * r12 * V0a, lam) / GPa, 0.0, "GPa",
               "an Eq.-12 rest lattice (sigma = 0) would read this pressure from the mixture EOS (p_mix, Brent): "
               "mechanics and thermodynamics would disagree at rest; with the rule used it is 0");
}

} // namespace

void add_dem_mixture_pressure_cases(std::vector<verify::Case>& out) {
    out.push_back({"dem.mixture_pressure",
                   "DEM: lattice sigma_xx of every lambda mixture vs the mixture EOS p_mix(V, lambda) (Option A')",
                   run_mixture_pressure, verify::Cost{.quick_s = 0.04, .full_s = 0.05}});
}

} // namespace shockdem::verification
