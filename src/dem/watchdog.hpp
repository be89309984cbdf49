#pragma once
// Stability watchdog of a run: an explicit stepper that goes unstable (a time step too long for the stiffened
// lattice, a degenerate mass, an impact far outside the bond tables) produces NaN or exploding velocities within
// a few steps, and a run must stop there with the step and the element, not finish with "-nan J" in its summary.
// The runner calls check_state() after every stretch of steps and check_energy() at every time-series row,
// before anything of that step is written, so what was written stays valid.
//   - non-finite position or velocity of any element;
//   - an element outside the box: x beyond the initial x extent of all bodies widened on each side by
//     margin = (that extent) + c_L * end_time (no material point moves faster than the longitudinal wave speed);
//   - runaway energy: the conserved sum (Totals::energy) drifts by more than half of the run's energy scale
//     (K0 + |U0| + D + |piston work| + |model work|); a stable run conserves it to ~1e-5 of that scale.
// Each failure is a SolverError (exit 1) naming the step, the time and the element's stable id.
#include "dem/simulation.hpp"

namespace shockdem::dem {

class StabilityWatchdog {
public:
    StabilityWatchdog(const Simulation& sim, double end_time_s);
    void check_state(const Simulation& sim) const;
    void check_energy(const Simulation& sim, const Totals& now) const;

private:
    [[noreturn]] void fail(const Simulation& sim, std::size_t i, const std::string& what) const;
    double x_lo_ = 0, x_hi_ = 0;
    double energy0_ = 0, scale0_ = 0;
};

} // namespace shockdem::dem
