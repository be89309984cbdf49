#include "dem/diagnostics.hpp"

#include "thermo/mixture.hpp"

#include <cmath>
#include <limits>

namespace shockdem::dem {

void VolumeRatioCalculator::compute(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J) {
    const std::size_t n = p.size();
    for (auto* v : {&a11_, &a12_, &a21_, &a22_, &b11_, &b12_, &b22_, &s2_}) v->assign(n, 0.0);  // no reallocation once sized
    count_.assign(n, 0);
    // A bond seen from either end gives the same products dx dX^T and dX dX^T, so each bond adds to both.
    for (std::size_t b = 0; b < bonds.size(); ++b) {
        const std::uint32_t i = bonds.i[b], j = bonds.j[b];
        const double dx = p.x[j] - p.x[i], dy = box.min_image_dy(p.y[j] - p.y[i]);
        const double dX = bonds.ref_dx[b], dY = bonds.ref_dy[b];
        const double q11 = dx * dX, q12 = dx * dY, q21 = dy * dX, q22 = dy * dY;
        const double r11 = dX * dX, r12 = dX * dY, r22 = dY * dY;
        const double s2 = (dx * dx + dy * dy) / (r11 + r22);
        for (const std::uint32_t k : {i, j}) {
            s2_[k] += s2;
            ++count_[k];
            a11_[k] += q11;
            a12_[k] += q12;
            a21_[k] += q21;
            a22_[k] += q22;
            b11_[k] += r11;
            b12_[k] += r12;
            b22_[k] += r22;
        }
    }
    J.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double detB = b11_[i] * b22_[i] - b12_[i] * b12_[i], tr = b11_[i] + b22_[i];
        // Bonds that do not span 2D give no deformation gradient: J = 1.
        J[i] = detB > 1e-8 * tr * tr ? (a11_[i] * a22_[i] - a12_[i] * a21_[i]) / detB : 1.0;
        // Non-affine neighbourhood (see diagnostics.hpp): the bonds kept their lengths but rotated.
        if (count_[i] > 0) {
            const double iso = s2_[i] / count_[i];
            if (J[i] < kNonAffineLow * iso || J[i] * kNonAffineHigh > iso) J[i] = iso;
        }
    }
}

void compute_volume_ratio(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J) {
    VolumeRatioCalculator c;
    c.compute(p, box, bonds, J);
}

double element_pressure(const BondLawMaterial& m, double J, double lambda) {
    if (!(J > 0.0)) return std::numeric_limits<double>::quiet_NaN();  // an inverted element has no volume
    const double V = J * m.parent.V0_m3_kg;
    if (!m.product || lambda == 0.0) return m.parent.pressure(V);
    return thermo::mixture_pressure(m.parent, *m.product, V, lambda).p_Pa;
}

} // namespace shockdem::dem
