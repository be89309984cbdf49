#pragma once
// Static response of an infinite perfect triangular lattice under a homogeneous deformation, evaluated by a
// lattice sum over one element's six bonds with the same pair kernel the stepper uses. This is the model's
// own static constitutive response: the reference for Rankine-Hugoniot checks of simulated shocks, and for
// the anisotropy table of spec §5. Stresses compression positive (diagnostics.hpp); independent of d and h.
#include "dem/bond_law.hpp"

namespace shockdem::dem {

struct LatticeStress {
    double sxx = 0.0, syy = 0.0, sxy = 0.0;  // [Pa]
    double J = 1.0;                          // area ratio det F
    double energy_density = 0.0;             // stored energy per reference area per thickness [J/m^3]
};

// Lattice with one bond at angle_deg from x, deformed by F = [[F11, F12], [F21, F22]], all pairs at the same
// product fraction lambda.
LatticeStress homogeneous_lattice_stress(const BondLaw& law, double angle_deg, double F11, double F12, double F21,
                                         double F22, double lambda = 0.0);

// Uniaxial strain along x with V/V0 = a (F = diag(a, 1)).
inline LatticeStress uniaxial_lattice_stress(const BondLaw& law, double angle_deg, double a, double lambda = 0.0) {
    return homogeneous_lattice_stress(law, angle_deg, a, 0.0, 0.0, 1.0, lambda);
}

// Isotropic compression with V/V0 = a (F = sqrt(a) I).
LatticeStress isotropic_lattice_stress(const BondLaw& law, double a, double lambda = 0.0);

} // namespace shockdem::dem
