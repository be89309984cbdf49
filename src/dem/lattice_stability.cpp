#include "dem/lattice_stability.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::dem {
namespace {

constexpr double kPi = 3.14159265358979323846;

struct BondBlock {
    double x, y;        // deformed bond vector
    double kxx, kxy, kyy;  // K_b
};

// Smallest eigenvalue of the symmetric 2x2 [[a, b], [b, c]].
double min_eig(double a, double b, double c) {
    const double m = 0.5 * (a + c), d = 0.5 * (a - c);
    return m - std::sqrt(d * d + b * b);
}

} // namespace

LatticeStability homogeneous_lattice_stability(const BondLaw& law, double angle_deg, double F11, double F12, double F21,
                                               double F22, double lambda, double rest_scale,
                                               const StabilityWavevectors& qs) {
    if (!(rest_scale > 0.0)) throw InputError(fmt::format("lattice stability: rest length {} must be positive", rest_scale));
    if (qs.samples < 4) throw InputError(fmt::format("lattice stability: {} wavevector samples (at least 4)", qs.samples));
    std::array<BondBlock, 6> bonds{};
    std::array<double, 2> b1{}, b2{};
    for (int k = 0; k < 6; ++k) {
        const double th = (angle_deg + 60.0 * k) * kPi / 180.0;
        const double X = std::cos(th), Y = std::sin(th);
        const double x = F11 * X + F12 * Y, y = F21 * X + F22 * Y;
        if (k == 0) b1 = {x, y};
        if (k == 1) b2 = {x, y};
        const double l = std::hypot(x, y), nx = x / l, ny = y / l;
        const BondValue v = bond_value(law, l / rest_scale, lambda);
        const double kl = -v.dphi_ds;                  // d(attractive force)/dl, per unit thickness
        const double kt = -v.phi / (l / rest_scale);   // attractive force / l
        bonds[static_cast<std::size_t>(k)] = {x, y, kl * nx * nx + kt * (1 - nx * nx), (kl - kt) * nx * ny,
                                              kl * ny * ny + kt * (1 - ny * ny)};
    }
    auto lowest_at = [&](double qx, double qy) {
        double a = 0, b = 0, c = 0;
        for (const auto& bd : bonds) {
            const double w = 1.0 - std::cos(qx * bd.x + qy * bd.y);
            a += w * bd.kxx;
            b += w * bd.kxy;
            c += w * bd.kyy;
        }
        return min_eig(a, b, c);
    };
    // Reciprocal vectors of the deformed lattice: g_i . b_j = 2 pi delta_ij.
    const double det = b1[0] * b2[1] - b1[1] * b2[0];
    if (!(std::abs(det) > 1e-12)) throw InputError("lattice stability: the deformation collapses the lattice (det F = 0)");
    const std::array<double, 2> g1 = {2 * kPi * b2[1] / det, -2 * kPi * b2[0] / det};
    const std::array<double, 2> g2 = {-2 * kPi * b1[1] / det, 2 * kPi * b1[0] / det};
    LatticeStability out;
    out.min_eigenvalue_Pa = HUGE_VAL;
    auto consider = [&](double qx, double qy) {
        const double e = lowest_at(qx, qy);
        if (e < out.min_eigenvalue_Pa) {
            out.min_eigenvalue_Pa = e;
            out.qx = qx;
            out.qy = qy;
        }
    };
    const int n = qs.samples;
    if (qs.periodic_width > 0.0) {
        // q_y = 2 pi m / W; q_x over one period of D's x-periodicity at the largest reciprocal x component.
        const double gx = std::max({std::abs(g1[0]), std::abs(g2[0]), std::abs(g1[0] + g2[0])});
        const double gy = std::max({std::abs(g1[1]), std::abs(g2[1]), std::abs(g1[1] + g2[1])});
        const int m_max = static_cast<int>(std::ceil(qs.periodic_width * gy / (2 * kPi)));
        for (int m = -m_max; m <= m_max; ++m)
            for (int i = 0; i < 2 * n; ++i) consider(-gx + gx * i / n, 2 * kPi * m / qs.periodic_width);
    } else {
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const double u = static_cast<double>(i) / n, w = static_cast<double>(j) / n;
                consider(u * g1[0] + w * g2[0], u * g1[1] + w * g2[1]);
            }
    }
    const double k0 = std::abs(bond_rest_stiffness(law));
    out.relative = out.min_eigenvalue_Pa / k0;
    out.stable = out.relative >= -1e-9;
    return out;
}

LatticeStability plateau_stability(const BondLaw& law, const BondLawMaterial& m, double angle_deg,
                                   double v_over_v0_parent, double lambda, const StabilityWavevectors& q) {
    return homogeneous_lattice_stability(law, angle_deg, v_over_v0_parent, 0.0, 0.0, 1.0, lambda,
                                         rest_radius_ratio(m, lambda), q);
}

double uniaxial_stability_limit(const BondLaw& law, const BondLawMaterial& m, double angle_deg, double lambda,
                                double v_lo, const StabilityWavevectors& q, double tol) {
    auto unstable = [&](double v) { return !plateau_stability(law, m, angle_deg, v, lambda, q).stable; };
    double hi = 1.0 - 1e-6;
    if (unstable(hi))
        throw SolverError(fmt::format("lattice stability: the lattice (lambda = {}) is unstable at rest", lambda));
    // March down in steps of 0.005 to the first unstable V/V0 (the sign may change more than once further down;
    // the limit is the first one met on compression), then bisect.
    for (double v = hi - 0.005; v >= v_lo; v -= 0.005) {
        if (!unstable(v)) {
            hi = v;
            continue;
        }
        double lo = v;
        while (hi - lo > tol) {
            const double mid = 0.5 * (lo + hi);
            (unstable(mid) ? lo : hi) = mid;
        }
        return 0.5 * (lo + hi);
    }
    return 0.0;
}

} // namespace shockdem::dem
