#pragma once
// Closed-form predictions of the coupled model in the flyer-plate geometry, computed WITHOUT the DEM from the
// study's Table 1 numbers (typed through the phases' data, not through the bond law or the stepper) and the
// bond-law design of dem/bond_law.hpp (spec §5, Option A', calibration with close-packed rows along y):
//
//  * sigma_alpha(a): uniaxial strain of the alpha lattice along x, a = V/V0alpha: by the Option A' design
//    sigma_xx = p_alpha(a) = B0a [a^-beta_a - 1].
//  * sigma_eps(a): the fully transformed lattice (lambda = 1) in the same flyer geometry, where the periodic width
//    keeps the alpha row spacing d0 while the bonds' rest length shrinks to l* = d0 sqrt(a*), a* = V0eps/V0alpha
//    (the radius rule). The +-30 deg bonds have length l = d0 sqrt(3/4 a^2 + 1/4); the eps table maps
//    s = l / l* to its calibration strain a_e with s^2 = 3/4 a_e^2 + 1/4 and carries F/l = h p_eps(a_e)/(sqrt3 a_e);
//    the lattice's sigma_xx = (F/l) sqrt3 a / h, so sigma_eps(a) = p_eps(a_e) a / a_e with
//    a_e^2 = [(3/4 a^2 + 1/4)/a* - 1/4] / (3/4). Not the eps EOS pressure at V = a V0alpha: the isotropic radius
//    change under lateral constraint leaves a deviatoric stress (sigma_xx > p).
//  * pressure_eps(a): the hydrodynamic picture of the same state (sigma_xx = p, no deviator): the eps Murnaghan
//    pressure at V = a V0alpha, p_eps = B0e [(a V0alpha / V0eps)^-beta_e - 1]. The 1D hydrodynamic model of the
//    study's equations has its P2 on this curve (issue 18, item 5).
//  * the shock heating of the Rankine-Hugoniot jump: e = sigma (V0 - V)/2 - integral_V^V0 sigma dV (the energy
//    the jump gives beyond the cold curve, which the damped lattice turns into heat), dT_irr = e / c_v.
#include "thermo/two_phase.hpp"

namespace shockdem::verification::transition {

struct FlyerCurves {
    double rho0, V0a, B0a, beta_a, V0e, B0e, beta_e, cv_a, gamma_a, T0;
    explicit FlyerCurves(const thermo::TwoPhaseMaterial& m);
    double sigma_alpha(double a) const;
    double sigma_eps(double a) const;
    double pressure_eps(double a) const;
    double heat_alpha_J_kg(double a) const;       // Rankine-Hugoniot heat of a jump from rest to a on sigma_alpha
    double temperature_alpha(double a) const;     // T_r (Eq. 3) + heat / c_v behind such a jump
};

// The shock threshold: the alpha jump from rest at which dG(p, T) = dG_forward (Eqs. 8-10 through thermo::Phase).
struct ThresholdState {
    double a = 1.0, sigma_Pa = 0.0, up_m_s = 0.0, us_m_s = 0.0, T_K = 0.0, heat_J_kg = 0.0;
};
ThresholdState shock_threshold(const thermo::TwoPhaseMaterial& m, const FlyerCurves& c);

// Two jumps: rest -> state 1 (sigma1 on the alpha curve) -> final state on the eps curve with particle velocity u2.
struct TwoJumpState {
    double a1, u1, sigma1, a2, sigma2, us2_lab;
};
// Final curve: the transformed lattice's sigma_eps (the DEM model), or the hydrodynamic pressure_eps.
enum class FinalCurve { Lattice, Hydrodynamic };
TwoJumpState two_jump(const FlyerCurves& c, double sigma1_Pa, double u2_m_s, FinalCurve curve = FinalCurve::Lattice);

// Overdrive: the eps state on the Rayleigh line from rest through state 1 (the transformation wave as fast as the
// first wave). Returns the final state and the symmetric-impact speed 2 u that reaches it.
struct OverdriveState {
    double a, sigma_Pa, up_m_s, impact_m_s;
};
OverdriveState overdrive(const FlyerCurves& c, double sigma1_Pa);

} // namespace shockdem::verification::transition
