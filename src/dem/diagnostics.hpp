#pragma once
// Per-element and global diagnostics (spec §1 req. 3, issue 4 "Per-element diagnostics").
//
// Sign convention: stresses are positive in compression (like pressure), so sigma_xx behind a shock is > 0.
//  - Virial stress of element i: sigma_i = 1/(2 A_i h) sum_j F_ij l_ij n_ij n_ij^T, F_ij the total central
//    force of the pair (potential + damping, positive = repulsive), A_i = cell_area_i * J_i the current cell area.
//    The mirror wall counts as a pair whose image takes the other half. Meaningful inside a body (a surface
//    element misses neighbours).
//  - Volume ratio J_i = det F_i, F_i the least-squares deformation gradient over i's bonded neighbours:
//    F = (sum_b dx_b dX_b^T)(sum_b dX_b dX_b^T)^-1 (2x2, closed form), dX the reference and dx the current bond
//    vector (minimum image). Frame invariant; exact for a homogeneous deformation. An element with bonds
//    spanning less than 2D (fewer than 2 non-parallel bonds) gets J = 1.
//    Non-affine guard: with few bonds (a boundary filler has three) the neighbours can slide around an element,
//    rotating its bond vectors toward one line while their lengths hardly change; det F then falls toward 0
//    (seen: J = 0.22 with bond stretches 0.94-1.17, a 21 TPa "pressure") although nothing is compressed. So J
//    is replaced by the isotropic bond measure mean(s_b^2), s_b = |dx_b| / |dX_b|, when J / mean(s^2) leaves
//    [kNonAffineLow, 1 / kNonAffineHigh] = [0.8, 1.053]. A homogeneously strained lattice stays inside: uniaxial
//    strain a (the shock state) gives J = a and, averaging a^2 cos^2 t + sin^2 t over the three bond families,
//    mean s^2 = (1 + a^2)/2 for every orientation, a ratio 2a/(1 + a^2) in [0.845, 1] for a >= 0.55 (the bond
//    table's end) and in tension; isotropic strain gives 1. (A surface element with four bonds reaches 0.8 at
//    a = 0.62, ~100 GPa.) So the lattice cases keep det F; only non-affine neighbourhoods change.
//    Thermal pressure (ElementModel::applies_thermal_pressure): the virial of the thermal-pressure forces is added,
//    each bond's half to each end like a pair's (thermal_pressure_forces.hpp; the symmetric part for sigma_xy, the
//    force is not central): in a homogeneous lattice it is exactly p_th I, so sigma = cold lattice stress + p_th.
//  - Pressure p_i from the mixture EOS at the element's specific volume V_i = J_i V0_parent and lambda_i
//    (thermo::mixture_pressure). In uniaxial strain along the calibration direction of Option A', p_i equals
//    sigma_xx by construction. With a thermal pressure, p_i adds the element's thermal pressure (the p_th the forces
//    carry, Particles::thermal_pressure): p_i = p_cold(J_i, lambda_i) + p_th,i is then the element's EOS pressure,
//    the same thing sigma adds the thermal virial for (without it, sigma_xx - p read p_th as a deviator).
#include "dem/bond_law.hpp"
#include "dem/box.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"
#include "dem/strain.hpp"

#include <vector>

namespace shockdem::dem {

struct ElementDiagnostics {
    std::vector<double> sxx, syy, sxy;  // [Pa], compression positive
    std::vector<double> J;              // current / reference area
    std::vector<double> pressure;       // [Pa] from the EOS at J (cold curve + the element's thermal pressure)
};

struct Totals {
    double kinetic = 0.0;      // sum 1/2 m v^2 [J]
    double potential = 0.0;    // bonds + contacts + mirror wall [J]
    double dissipated = 0.0;   // accumulated damping work [J]
    double piston_work = 0.0;  // work done on the system by the piston [J]
    double model_work = 0.0;   // pair-energy change caused by the element model's radius/lambda changes [J]
    // Accumulated work of the thermal-pressure forces on the lattice [J]: per step sum_i p_i (V_i(t + dt) - V_i(t)),
    // p_i the thermal pressure of the forces that drove the drift (StepContext::thermal_work); 0 unless the element
    // model applies a thermal pressure. The model debits the elements' thermal energy by the same amount.
    double thermal_work = 0.0;
    double px = 0.0, py = 0.0; // momentum [kg m/s]
    double mass = 0.0;         // [kg]
    // Conserved: kinetic + potential + dissipated - piston_work - model_work - thermal_work (the element model changes
    // the pair energies at fixed positions when it changes radii or lambda, and its thermal pressure pushes the
    // lattice: both are work done on the lattice). With a constant thermal pressure W_th telescopes to
    // sum p (V(t) - V(0)) and the sum closes to the Verlet error; with a varying one, to O(dt) (p is taken at the
    // step's start).
    double energy() const { return kinetic + potential + dissipated - piston_work - model_work - thermal_work; }
};

// J per element (see above). Allocates its sums on every call; per-step callers use VolumeRatioCalculator (strain.hpp).
void compute_volume_ratio(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J);

// Pressure from the EOS at J and lambda (parent EOS only when `m.product` is absent).
double element_pressure(const BondLawMaterial& m, double J, double lambda);

} // namespace shockdem::dem
