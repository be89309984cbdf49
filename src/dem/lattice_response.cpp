#include "dem/lattice_response.hpp"

#include "dem/pair_terms.hpp"

#include <cmath>

namespace shockdem::dem {

LatticeStress homogeneous_lattice_stress(const BondLaw& law, double angle_deg, double F11, double F12, double F21,
                                         double F22, double lambda, double rest_scale) {
    // One element of a perfect lattice (reference spacing 1, h = 1: the stress does not depend on either) and
    // its six neighbours, each bond deformed affinely, rest length rest_scale; sigma = 1/(2 A) sum F l n n,
    // A = (sqrt3/2) det F. energy_density is per reference area.
    constexpr double pi = 3.14159265358979323846;
    LatticeStress out;
    out.J = F11 * F22 - F12 * F21;
    const double A = 0.5 * std::sqrt(3.0) * out.J;
    double e = 0.0;
    std::visit(
        [&](const auto& l) {
            for (int k = 0; k < 6; ++k) {
                const double th = (angle_deg + 60.0 * k) * pi / 180.0;
                const double X = std::cos(th), Y = std::sin(th);
                const double dx = F11 * X + F12 * Y, dy = F21 * X + F22 * Y;
                const auto r = evaluate_pair_with_energy<false>(l, NoDamping{}, 1.0, dx, dy, 0.0, 0.0, rest_scale, lambda, 0.0);
                out.sxx += 0.5 * r.f_over_r * dx * dx;
                out.syy += 0.5 * r.f_over_r * dy * dy;
                out.sxy += 0.5 * r.f_over_r * dx * dy;
                e += 0.5 * r.energy;  // each bond shared by two elements
            }
        },
        law);
    out.sxx /= A;
    out.syy /= A;
    out.sxy /= A;
    out.energy_density = e / (0.5 * std::sqrt(3.0));
    return out;
}

LatticeStress isotropic_lattice_stress(const BondLaw& law, double a, double lambda) {
    const double f = std::sqrt(a);
    return homogeneous_lattice_stress(law, 0.0, f, 0.0, 0.0, f, lambda);
}

} // namespace shockdem::dem

namespace shockdem::dem {

LatticeStress uniaxial_lattice_stress_from_rest(const BondLaw& law, const BondLawMaterial& m, double angle_deg,
                                                double v_over_v0_parent, double lambda) {
    const double c = rest_radius_ratio(m, lambda);
    return homogeneous_lattice_stress(law, angle_deg, v_over_v0_parent / c, 0.0, 0.0, c, lambda, c);
}

LatticeStress uniaxial_lattice_stress_fixed_parent_width(const BondLaw& law, const BondLawMaterial& m, double angle_deg,
                                                         double v_over_v0_parent, double lambda) {
    return homogeneous_lattice_stress(law, angle_deg, v_over_v0_parent, 0.0, 0.0, 1.0, lambda, rest_radius_ratio(m, lambda));
}

} // namespace shockdem::dem
