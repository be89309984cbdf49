// dem.wave_speed: a small-amplitude longitudinal wave driven by a piston into a periodic strip, at lattice
// angles 0 (along a bond) and 30 deg (perpendicular to close-packed rows), against the analytic long-wave speed
// of Option A' by design, c_L = sqrt(K_T / rho0) with Table 1 typed (verification/table1.hpp): sigma_xx = p at small
// uniaxial strain means a longitudinal modulus K_T. (cL_formula: the law's own lattice formula
// c_L = sqrt(9 k0 d^2 / (8 m)) (bond_law.hpp) agrees with that design target - a consistency row.)
#include "verification/dem/dem_cases_common.hpp"
#include "analysis/fronts.hpp"
#include "verification/registry.hpp"
#include "verification/table1.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;
using namespace dem_cases;
constexpr double sqrt3 = 1.7320508075688772;

// Front position: the largest x where the x-binned particle velocity crosses half the piston speed, by linear
// interpolation between bins (bins of one lattice pitch along x).
double front_position(const dem::Particles& p, double pitch, double x0, double half) {
    std::map<long, std::pair<double, int>> bins;
    for (std::size_t i = 0; i < p.size(); ++i) {
        auto& b = bins[std::lround((p.x[i] - x0) / pitch)];
        b.first += p.vx[i];
        b.second += 1;
    }
    double front = 0.0, prev_x = 0.0, prev_v = 0.0;
    bool have = false;
    for (const auto& [k, b] : bins) {
        const double x = x0 + static_cast<double>(k) * pitch, v = b.first / b.second;
        if (have && prev_v >= half && v < half) front = prev_x + (prev_v - half) / (prev_v - v) * (x - prev_x);
        prev_x = x;
        prev_v = v;
        have = true;
    }
    return front;
}

// c_L of Option A' from Table 1 as typed: sqrt(166 GPa / 7870 kg/m^3) = 4592.7 m/s.
double design_wave_speed() { return std::sqrt(table1::alpha.KT / table1::alpha.rho0); }

double measured_speed(double angle, std::size_t length_pitches) {
    const double d = 9e-6, up = 1.0;  // 1 m/s: u_p / c_L ~ 2e-4, nonlinear speed shift ~ 1.3 u_p / c ~ 3e-4
    const double pitch = angle == 0.0 ? d : 0.5 * sqrt3 * d;
    const double height = angle == 0.0 ? 2 * sqrt3 * d : 3 * d;  // >= 2 d: no pair bonds through two images
    dem::Configuration c = dem::empty_configuration(0.0, height, true, d, d, rho0_alpha());
    dem::LatticeRectangle r;
    r.length = static_cast<double>(length_pitches) * pitch;
    r.height = height;
    r.diameter = d;
    r.angle_deg = angle;
    dem::add_lattice_rectangle(c, r);
    dem::form_bonds(c);
    const double x_first = *std::min_element(c.particles.x.begin(), c.particles.x.end());
    for (std::size_t i = 0; i < c.particles.size(); ++i)
        if (c.particles.x[i] < x_first + 1.2 * pitch) c.particles.body[i] = 9;  // the piston: first two pitches
    dem::SimulationParams sp;
    sp.bond_law = law(dem::BondLawKind::UniaxialTabulated);
    sp.piston = {true, 9, up, 0.0};
    dem::Simulation sim(std::move(c), iron_bond_material(), sp);
    const double L = r.length, transit = L / design_wave_speed();
    // Fit the front position over [0.25, 0.8] of the transit time (away from the piston's start-up transient and
    // the far free end).
    std::vector<double> ts, xs;
    const long n_samples = 12;
    for (long k = 0; k < n_samples; ++k) {
        const double t = transit * (0.25 + 0.55 * static_cast<double>(k) / static_cast<double>(n_samples - 1));
        sim.advance(std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((t - sim.time()) / sim.dt()))));
        ts.push_back(sim.time());
        // Bins of one site spacing along x (half a diameter at 0 deg, where rows alternate by d/2).
        xs.push_back(front_position(sim.particles(), angle == 0.0 ? 0.5 * d : pitch, x_first, 0.5 * up));
    }
    return analysis::fit_line(ts, xs).speed;  // least-squares front speed, the same fit shock analysis uses
}

void run(verify::CaseContext& ctx) {
    const std::size_t n = ctx.quick() ? 600 : 2000;
    const auto lawA1 = dem::make_bond_law(law(dem::BondLawKind::UniaxialTabulated), iron_bond_material());
    for (double angle : {0.0, 30.0}) {
        const double v = measured_speed(angle, n);
        // The half-amplitude point of a dispersive step front travels at the long-wave speed; its spread grows
        // like t^(1/3) symmetrically, the linear fit removes the start-up offset, and the 1 m/s amplitude shifts
        // the speed by ~3e-4. 0.5 % covers these plus the bin interpolation (a fraction of d over > 400 d).
        ctx.check(Basis::Analytic, fmt::format("cL_{:.0f}deg", angle),
                  fmt::format("front speed of a 1 m/s piston wave at lattice angle {:.0f} deg (Option A')", angle), v,
                  design_wave_speed(), Tolerance::relative_to_reference(5e-3), "m/s",
                  "c_L = sqrt(K_T / rho0), Table 1 typed (Option A' design: longitudinal modulus K_T)");
    }
    ctx.check(Basis::Consistency, "cL_formula", "lattice c_L of the Option A' table vs its design target sqrt(K_T/rho0)",
              dem::lattice_wave_speed(lawA1, rho0_alpha()), design_wave_speed(), Tolerance::relative_to_reference(1e-8), "m/s",
              "the law's calibration target (spline error ~1e-10)");
}

} // namespace

void add_dem_wave_speed_cases(std::vector<verify::Case>& out) {
    out.push_back({"dem.wave_speed", "DEM: small-amplitude longitudinal wave speed at 0 and 30 deg vs analytic c_L", run,
                   verify::Cost{.quick_s = 0.25, .full_s = 2.3}});
}

} // namespace shockdem::verification
