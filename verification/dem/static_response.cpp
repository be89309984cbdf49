// dem.static: static lattice response on real particles vs the bond laws' design targets (spec §1 req. 1, §5):
//   Option A, isotropic compression: mean stress = Murnaghan p(V/V0);
//   Option A', uniaxial strain in its calibration orientation (30 deg: perpendicular to close-packed rows, the
//   study's flyer; 0 deg: along a row): sigma_xx = p(V/V0); and the element pressure from J equals sigma_xx.
// These rows check each law against its own calibration target (basis consistency: the design holds, not
// validation). dem.anisotropy: sigma_xx vs lattice orientation at finite uniaxial strain for Option A'
// (calibrated at 30 deg, loaded at 0 deg) and Option A in uniaxial strain, against the same lattice sums done by
// the independent implementation from the laws' closed-form designs (verification/reference/).
#include "dem/lattice_response.hpp"
#include "verification/dem/dem_cases_common.hpp"
#include "verification/reference/reference_table.hpp"
#include "verification/registry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;
using namespace dem_cases;
constexpr double sqrt3 = 1.7320508075688772;
constexpr double GPa = 1e9;

std::size_t central(const dem::Particles& p, double cx, double cy) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (std::hypot(p.x[i] - cx, p.y[i] - cy) < std::hypot(p.x[best] - cx, p.y[best] - cy)) best = i;
    return best;
}

// Stress tensor of an interior element of a block deformed homogeneously by diag(fx, fy) about its centre.
struct Measured { double sxx, syy, p_from_J; };
Measured deformed_block(dem::BondLawParams lp, double angle, bool periodic, double fx, double fy) {
    const double d = 9e-6;
    const double height = periodic ? (angle == 0.0 ? 2 * sqrt3 * d : 4 * d) : 20 * d;
    dem::Configuration c = dem::empty_configuration(0.0, height, periodic, d, d, rho0_alpha());
    dem::LatticeRectangle r;
    r.length = 20 * d;
    r.height = height;
    r.diameter = d;
    r.angle_deg = angle;
    dem::add_lattice_rectangle(c, r);
    dem::form_bonds(c);
    const double cx = 10 * d, cy = 0.5 * height;
    const std::size_t i = central(c.particles, cx, cy);
    for (std::size_t k = 0; k < c.particles.size(); ++k) {
        c.particles.x[k] = cx + fx * (c.particles.x[k] - cx);
        c.particles.y[k] = cy + fy * (c.particles.y[k] - cy);
    }
    dem::SimulationParams sp;
    sp.bond_law = lp;
    dem::Simulation sim(std::move(c), iron_bond_material(), sp);
    const auto diag = sim.element_diagnostics();
    return {diag.sxx[i], diag.syy[i], diag.pressure[i]};
}

void run_static(verify::CaseContext& ctx) {
    const auto& eos = study_iron().material.parent.eos();
    // 0.5 % is the spec's requirement (§1 req. 1); by construction the agreement is at the spline's ~1e-9.
    const auto tol = Tolerance::relative_to_reference(5e-3);
    for (double a : {0.9, 0.8, 0.7}) {
        const double p = eos.pressure_at_ratio(a) / GPa;
        const auto iso = deformed_block(law(dem::BondLawKind::HydrostaticMurnaghan), 30.0, false, std::sqrt(a), std::sqrt(a));
        ctx.check(Basis::Consistency, fmt::format("A_isotropic_{:.2f}", a), fmt::format("Option A, isotropic V/V0 = {:.2f}: mean stress", a),
                  0.5 * (iso.sxx + iso.syy) / GPa, p, tol, "GPa", "Murnaghan p = B0[(V0/V)^beta - 1], alpha");
        const auto u30 = deformed_block(law(dem::BondLawKind::UniaxialTabulated, 30.0), 30.0, true, a, 1.0);
        ctx.check(Basis::Consistency, fmt::format("A1_uniaxial30_{:.2f}", a),
                  fmt::format("Option A' (30 deg), uniaxial V/V0 = {:.2f} perpendicular to rows: sigma_xx", a), u30.sxx / GPa,
                  p, tol, "GPa", "Murnaghan p(V/V0), alpha");
        const auto u0 = deformed_block(law(dem::BondLawKind::UniaxialTabulated, 0.0), 0.0, true, a, 1.0);
        ctx.check(Basis::Consistency, fmt::format("A1_uniaxial0_{:.2f}", a),
                  fmt::format("Option A' (0 deg), uniaxial V/V0 = {:.2f} along a row: sigma_xx", a), u0.sxx / GPa, p, tol,
                  "GPa", "Murnaghan p(V/V0), alpha");
        // Element pressure from J through the EOS equals sigma_xx in the 1D case (spec §1 req. 3).
        ctx.check(Basis::Consistency, fmt::format("p_from_J_{:.2f}", a), fmt::format("element pressure from J vs sigma_xx, V/V0 = {:.2f}", a),
                  u30.p_from_J / GPa, u30.sxx / GPa, tol, "GPa", "p_i = p_EOS(J_i V0) (diagnostics.hpp)");
    }
}

void run_anisotropy(verify::CaseContext& ctx) {
    const auto m = iron_bond_material();
    const auto lawA1 = dem::make_bond_law(law(dem::BondLawKind::UniaxialTabulated, 30.0), m);
    const auto lawA = dem::make_bond_law(law(dem::BondLawKind::HydrostaticMurnaghan), m);
    const double ratios[] = {0.93, 0.90, 0.85};
    verify::DataTable t;
    t.id = "dem_anisotropy";
    t.title = "Option A' (calibrated at 30 deg): sigma_xx [GPa] in uniaxial strain vs lattice angle";
    t.columns = {"angle_deg", "sigma_xx_GPa_V0.93", "sigma_xx_GPa_V0.90", "sigma_xx_GPa_V0.85"};
    for (int ang = 0; ang <= 60; ang += 5) {
        std::vector<double> row{static_cast<double>(ang)};
        for (double a : ratios) row.push_back(dem::uniaxial_lattice_stress(lawA1, ang, a).sxx / GPa);
        t.rows.push_back(row);
    }
    ctx.table(t);
    // The spline tables reproduce their closed-form design to ~3e-10 of the stress (bond_law.hpp, node tables); in
    // the anisotropy in % that is ~1e-7 points. 1e-4 points (1e-6 of the stress ratio) is far above it.
    const char* spec_text[] = {"6-9 %", "14 %", "25-30 %"};
    const char* arg[] = {"0.93", "0.90", "0.85"};
    for (int k = 0; k < 3; ++k) {
        const double a = ratios[k];
        const double s0 = dem::uniaxial_lattice_stress(lawA1, 0.0, a).sxx, s30 = dem::uniaxial_lattice_stress(lawA1, 30.0, a).sxx;
        const double ref = 100.0 * std::abs(reference::value_at("A1_sigma_xx_0deg", a) / reference::value_at("A1_sigma_xx_30deg", a) - 1.0);
        ctx.check(Basis::Independent, fmt::format("A1_0_vs_30_{}", arg[k]),
                  fmt::format("Option A': |sigma_xx(0 deg) / sigma_xx(30 deg) - 1| at V/V0 = {:.2f}", a),
                  100.0 * std::abs(s0 / s30 - 1.0), ref, Tolerance::absolute(1e-4), "%",
                  fmt::format("lattice sum of the 30 deg closed-form design loaded at 0 deg, mpmath (sigma_xx(0) = {:.4f} "
                              "GPa); spec §5 expects {} (a nearest-neighbour central-force lattice is anisotropic at finite "
                              "strain); the code's sigma_xx(0) = {:.4f}, sigma_xx(30) = {:.4f} GPa",
                              reference::value_at("A1_sigma_xx_0deg", a), spec_text[k], s0 / GPa, s30 / GPa));
    }
    const double a = 0.93;
    const double p = m.parent.pressure_at_ratio(a);
    ctx.check(Basis::Independent, "A_uniaxial_over_p_0.93", "Option A: sigma_xx / p in uniaxial strain at V/V0 = 0.93 (30 deg)",
              dem::uniaxial_lattice_stress(lawA, 30.0, a).sxx / p, reference::value_at("A_uniaxial_over_p", a),
              Tolerance::relative_to_reference(1e-6), "-",
              "lattice sum of F(r) = (h r/sqrt3) B0 [(r0/r)^(2 beta) - 1], mpmath; spec §5: ~1.5 (P-wave modulus 1.5 K), "
              "so Option A's Hugoniot is too stiff");
}

} // namespace

void add_dem_static_cases(std::vector<verify::Case>& out) {
    out.push_back({"dem.static", "DEM: static lattice response vs Murnaghan p(V) (Options A and A')", run_static,
                   verify::Cost{.quick_s = 0.1, .full_s = 0.1}});
    out.push_back({"dem.anisotropy", "DEM: Option A' sigma_xx vs lattice orientation at finite strain", run_anisotropy,
                   verify::Cost{.quick_s = 0.02, .full_s = 0.05}});
}

} // namespace shockdem::verification
