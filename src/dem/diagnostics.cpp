#include "dem/diagnostics.hpp"

#include "thermo/mixture.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <limits>

namespace shockdem::dem {

void compute_volume_ratio(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J) {
    const std::size_t n = p.size();
    // Per element: A = sum dx dX^T, B = sum dX dX^T over its bonds (a bond seen from either end gives the same
    // products), F = A B^-1, J = det A / det B.
    std::vector<Eigen::Matrix2d> A(n, Eigen::Matrix2d::Zero()), B(n, Eigen::Matrix2d::Zero());
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        const std::uint32_t i = bonds.i[b], j = bonds.j[b];
        const Eigen::Vector2d dx(p.x[j] - p.x[i], box.min_image_dy(p.y[j] - p.y[i]));
        const Eigen::Vector2d dX(bonds.ref_dx[b], bonds.ref_dy[b]);
        const Eigen::Matrix2d a = dx * dX.transpose(), bb = dX * dX.transpose();
        A[i] += a;
        A[j] += a;
        B[i] += bb;
        B[j] += bb;
    }
    J.assign(n, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        const double detB = B[i].determinant(), tr = B[i].trace();
        if (!(detB > 1e-8 * tr * tr)) continue;  // bonds do not span 2D: no deformation gradient
        const Eigen::Matrix2d F = A[i] * B[i].inverse();
        J[i] = F.determinant();
    }
}

double element_pressure(const BondLawMaterial& m, double J, double lambda) {
    if (!(J > 0.0)) return std::numeric_limits<double>::quiet_NaN();  // an inverted element has no volume
    const double V = J * m.parent.V0_m3_kg;
    if (!m.product || lambda == 0.0) return m.parent.pressure(V);
    return thermo::mixture_pressure(m.parent, *m.product, V, lambda).p_Pa;
}

} // namespace shockdem::dem
