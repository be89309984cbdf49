#pragma once
// The hook for per-element physics that the stepper does not know about (the coming thermodynamics + kinetics
// coupling: temperature, lambda, radius change with lambda, pressure). The Simulation calls advance() once per
// step, after the drift (positions at t + dt, velocities at t + dt/2) and before the force evaluation, so a
// radius change made here acts on this step's forces. Implementations may change lambda, temperature,
// pressure, radius and dissipated_energy; they must not change positions, velocities, masses or the arrays'
// sizes. The dissipated_power array then holds the damping power of the previous force evaluation (at t), so
// viscous heating over [t, t + dt] is dissipated_power * dt (Eq. 7).
#include "dem/box.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <cstdint>

namespace shockdem::dem {

struct StepContext {
    double t = 0.0;          // time at the start of the step [s]
    double dt = 0.0;         // step [s]
    std::int64_t step = 0;   // index of the step being taken (0 for the first)
    const Box& box;
    const BondList& bonds;        // bonded pairs (for conduction and the deformation gradient)
    const ContactList& contacts;  // contact candidates (a pair touches while l < r_i + r_j)
};

class ElementModel {
public:
    virtual ~ElementModel() = default;
    virtual void advance(const StepContext& ctx, Particles& p) = 0;
};

} // namespace shockdem::dem
