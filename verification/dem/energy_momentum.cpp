// dem.energy: energy conservation of the velocity-Verlet stepper with damping off, and its observed order in dt.
// dem.momentum: total momentum in a flyer impact (with damping) conserved to round-off.
#include "verification/dem/dem_cases_common.hpp"
#include "verification/registry.hpp"

#include <algorithm>
#include <cmath>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;
using namespace dem_cases;

// Largest |E(t) - E(0)| / K(0) sampled every `every` steps over `steps` steps.
double max_energy_error(std::size_t cols, double courant, long steps, long every) {
    dem::SimulationParams sp;
    sp.courant = courant;
    dem::Simulation sim(short_flyer(cols, 500.0), iron_bond_material(), sp);
    const auto t0 = sim.totals();
    double worst = 0.0;
    for (long k = 0; k < steps; k += every) {
        sim.advance(every);
        worst = std::max(worst, std::abs(sim.totals().energy() - t0.energy()) / t0.kinetic);
    }
    return worst;
}

void run_energy(verify::CaseContext& ctx) {
    const std::size_t cols = ctx.quick() ? 100 : 300;
    const long steps = 10000;
    const double C = 0.1;  // the default Courant number
    const double e1 = max_energy_error(cols, C, steps, 50);
    const double e2 = max_energy_error(cols, C / 2, 2 * steps, 100);
    // The stiffest lattice mode has omega_max dt = 2 C / 0.866 = 0.23 at C = 0.1; velocity Verlet's energy error for
    // a mode is bounded by ~(omega dt)^2 / 8 of its energy, and the stiffest modes hold a small share of the impact
    // energy, so 1e-3 of the impact energy is a bound the scheme must meet (not a fitted number).
    ctx.check(Basis::Conservation, "drift_C0.1", "max |E - E0| / K0 over 1e4 steps, damping off, Courant 0.1", e1, 0.0, Tolerance::absolute(1e-3),
              "-", "velocity Verlet, flyer impact at 500 m/s, " + std::to_string(6 * cols) + " elements");
    const double order = std::log2(e1 / e2);
    // Second order in dt; the max-norm of an oscillating error sampled at discrete times and the non-smooth
    // onset of compression-only contacts perturb the ratio, so +-0.3 on the order.
    ctx.check(Basis::Convergence, "order", "observed order of the energy error (Courant 0.1 vs 0.05, same physical time)", order, 2.0,
              Tolerance::absolute(0.3), "-", "velocity Verlet is second order");
}

void run_momentum(verify::CaseContext& ctx) {
    const std::size_t cols = ctx.quick() ? 100 : 300;
    dem::SimulationParams sp;
    sp.damping_fraction = 0.2;  // damping forces are pair forces too
    dem::Simulation sim(short_flyer(cols, 500.0), iron_bond_material(), sp);
    const auto t0 = sim.totals();
    sim.advance(10000);
    const auto t1 = sim.totals();
    // Every pair force is applied as +f / -f, so the momentum changes only by round-off: each step adds
    // ~eps * sum|f_i| dt, a random walk; over 1e4 steps that stays below 1e-11 |p0| (measured ~1e-14).
    ctx.check(Basis::Conservation, "px", "|px(end) - px(0)| / |px(0)| after 1e4 steps of an impact", std::abs(t1.px - t0.px) / std::abs(t0.px),
              0.0, Tolerance::absolute(1e-11), "-", "pair forces equal and opposite");
    ctx.check(Basis::Conservation, "py", "|py(end)| / |px(0)|", std::abs(t1.py) / std::abs(t0.px), 0.0, Tolerance::absolute(1e-11), "-",
              "no transverse momentum initially");
}

} // namespace

void add_dem_energy_momentum_cases(std::vector<verify::Case>& out) {
    out.push_back({"dem.energy", "DEM: energy conservation (damping off) and second-order convergence in dt", run_energy,
                   verify::Cost{.quick_s = 0.4, .full_s = 0.8}});
    out.push_back({"dem.momentum", "DEM: momentum conservation in a damped flyer impact", run_momentum,
                   verify::Cost{.quick_s = 0.17, .full_s = 0.4}});
}

} // namespace shockdem::verification
