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

// Lattice with one bond at angle_deg from x, deformed by F = [[F11, F12], [F21, F22]] from its reference state,
// all pairs at the same product fraction lambda and rest length l0 = rest_scale x (reference spacing). J = det F
// is relative to the reference lattice. rest_scale = 1: the reference is the lattice's own rest state. For a
// lattice of mixture lambda whose elements started as parent elements (the reference is the parent lattice),
// rest_scale = rest_radius_ratio(material, lambda) and J = V / V0parent.
LatticeStress homogeneous_lattice_stress(const BondLaw& law, double angle_deg, double F11, double F12, double F21,
                                         double F22, double lambda = 0.0, double rest_scale = 1.0);

// Uniaxial strain along x with V/V0 = a (F = diag(a, 1)) from the lattice's own rest state; with lambda > 0
// that is the rest state of the lambda lattice (spacing 2 r(lambda)), a = V / V0mix(lambda).
inline LatticeStress uniaxial_lattice_stress(const BondLaw& law, double angle_deg, double a, double lambda = 0.0) {
    return homogeneous_lattice_stress(law, angle_deg, a, 0.0, 0.0, 1.0, lambda);
}

// Isotropic compression with V/V0 = a (F = sqrt(a) I) from the lattice's own rest state.
LatticeStress isotropic_lattice_stress(const BondLaw& law, double a, double lambda = 0.0);

// The lambda lattice at specific volume V = v_over_v0_parent x V0parent, reached by uniaxial strain along x from
// ITS OWN rest state (spacing 2 r0 rest_radius_ratio; lateral spacing kept at that rest value), i.e.
// F = diag(v / c, c) on the parent reference, c = rest_radius_ratio(m, lambda). J = v_over_v0_parent. This is
// the calibration state: sigma_xx = p_mix(V, lambda) in the law's calibration orientation. v = c^2 is the rest
// state (zero stress); v = 1 is tension for lambda > 0 (the product is denser).
LatticeStress uniaxial_lattice_stress_from_rest(const BondLaw& law, const BondLawMaterial& m, double angle_deg,
                                                double v_over_v0_parent, double lambda);

// The lambda lattice at V = v_over_v0_parent x V0parent with its lateral spacing held at the PARENT reference
// value: F = diag(v, 1) on the parent reference lattice, rest length scaled by rest_radius_ratio(m, lambda).
// This is what a flyer plate of fixed periodic width sees after transforming in place: the lateral bonds are
// stretched by 1 / rest_radius_ratio relative to their new rest length, so sigma_yy < sigma_xx and sigma_xx
// differs from p_mix(V, lambda). J = v_over_v0_parent.
LatticeStress uniaxial_lattice_stress_fixed_parent_width(const BondLaw& law, const BondLawMaterial& m, double angle_deg,
                                                         double v_over_v0_parent, double lambda);

} // namespace shockdem::dem
