#include "verification/transition/static_curves.hpp"

#include "core/error.hpp"
#include "numerics/brent_root.hpp"

#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification::transition {

FlyerCurves::FlyerCurves(const thermo::TwoPhaseMaterial& m) {
    const auto& a = m.parent.data();
    const auto& e = m.product.data();
    rho0 = a.rho0_kg_m3;
    V0a = 1.0 / a.rho0_kg_m3;
    B0a = a.KT_Pa / a.beta;
    beta_a = a.beta;
    V0e = 1.0 / e.rho0_kg_m3;
    B0e = e.KT_Pa / e.beta;
    beta_e = e.beta;
    cv_a = a.cv_J_kgK;
    gamma_a = a.gamma0;
    T0 = m.T0_K;
}

double FlyerCurves::sigma_alpha(double a) const { return B0a * (std::pow(a, -beta_a) - 1.0); }

double FlyerCurves::sigma_eps(double a) const {
    const double astar = V0e / V0a;
    const double ae = std::sqrt(((0.75 * a * a + 0.25) / astar - 0.25) / 0.75);
    return B0e * (std::pow(ae, -beta_e) - 1.0) * a / ae;
}

double FlyerCurves::pressure_eps(double a) const { return B0e * (std::pow(a * V0a / V0e, -beta_e) - 1.0); }

double FlyerCurves::heat_alpha_J_kg(double a) const {
    // integral_a^1 B0 (x^-beta - 1) dx = B0 [(1 - a^(1 - beta)) / (1 - beta) - (1 - a)], times V0 per mass.
    const double cold = B0a * ((1.0 - std::pow(a, 1.0 - beta_a)) / (1.0 - beta_a) - (1.0 - a)) * V0a;
    return 0.5 * sigma_alpha(a) * V0a * (1.0 - a) - cold;
}

double FlyerCurves::temperature_alpha(double a) const {
    const double p = sigma_alpha(a);
    const double Tr = T0 * std::exp(gamma_a * (std::pow(p / B0a + 1.0, 1.0 / beta_a) - 1.0));  // Eq. 3
    return Tr + heat_alpha_J_kg(a) / cv_a;
}

ThresholdState shock_threshold(const thermo::TwoPhaseMaterial& m, const FlyerCurves& c) {
    const double target = m.thresholds.dG_forward_J_kg;
    auto f = [&](double a) { return m.gibbs_difference(c.sigma_alpha(a), c.temperature_alpha(a)) - target; };
    const auto a = numerics::brent_root(f, 0.85, 0.999, {0.0, 1e-14});
    if (!a) throw SolverError("shock threshold: dG does not reach the forward threshold for V/V0 in [0.85, 0.999]");
    ThresholdState s;
    s.a = *a;
    s.sigma_Pa = c.sigma_alpha(*a);
    s.up_m_s = std::sqrt(s.sigma_Pa * (1.0 - *a) / c.rho0);  // Rayleigh line from rest: sigma (1 - a) = rho0 up^2
    s.us_m_s = s.up_m_s / (1.0 - *a);
    s.T_K = c.temperature_alpha(*a);
    s.heat_J_kg = c.heat_alpha_J_kg(*a);
    return s;
}

TwoJumpState two_jump(const FlyerCurves& c, double sigma1, double u2, FinalCurve curve) {
    const auto sigma2_of = [&](double a) { return curve == FinalCurve::Lattice ? c.sigma_eps(a) : c.pressure_eps(a); };
    TwoJumpState s{};
    const auto a1 = numerics::brent_root([&](double a) { return c.sigma_alpha(a) - sigma1; }, 0.6, 1.0, {0.0, 1e-14});
    if (!a1) throw SolverError(fmt::format("two-jump: no alpha state at {} GPa", sigma1 * 1e-9));
    s.a1 = *a1;
    s.sigma1 = sigma1;
    s.u1 = std::sqrt(sigma1 * (1.0 - s.a1) / c.rho0);
    // Second jump in Lagrangian form: mass U (a1 - a2) = u2 - u1, momentum sigma2 - sigma1 = rho0 U (u2 - u1),
    // so (sigma_eps(a2) - sigma1)(a1 - a2) = rho0 (u2 - u1)^2.
    const double rhs = c.rho0 * (u2 - s.u1) * (u2 - s.u1);
    const auto a2 = numerics::brent_root([&](double a) { return (sigma2_of(a) - sigma1) * (s.a1 - a) - rhs; }, 0.6,
                                         s.a1 - 1e-9, {0.0, 1e-14});
    if (!a2) throw SolverError(fmt::format("two-jump: no eps state reached with up = {} m/s", u2));
    s.a2 = *a2;
    s.sigma2 = sigma2_of(s.a2);
    const double U = (u2 - s.u1) / (s.a1 - s.a2);  // Lagrangian speed (relative to the initial material)
    s.us2_lab = s.u1 + U * s.a1;                    // lab speed: material ahead moves at u1 with density rho0 / a1
    return s;
}

OverdriveState overdrive(const FlyerCurves& c, double sigma1) {
    const auto a1 = numerics::brent_root([&](double a) { return c.sigma_alpha(a) - sigma1; }, 0.6, 1.0, {0.0, 1e-14});
    if (!a1) throw SolverError(fmt::format("overdrive: no alpha state at {} GPa", sigma1 * 1e-9));
    const double slope = sigma1 / (1.0 - *a1);  // rho0 D1^2
    const auto a = numerics::brent_root([&](double x) { return c.sigma_eps(x) - slope * (1.0 - x); }, 0.55, *a1 - 1e-6,
                                        {0.0, 1e-14});
    if (!a) throw SolverError("overdrive: the Rayleigh line through the first wave does not meet the eps curve");
    OverdriveState o;
    o.a = *a;
    o.sigma_Pa = c.sigma_eps(*a);
    o.up_m_s = std::sqrt(o.sigma_Pa * (1.0 - *a) / c.rho0);
    o.impact_m_s = 2.0 * o.up_m_s;
    return o;
}

} // namespace shockdem::verification::transition
