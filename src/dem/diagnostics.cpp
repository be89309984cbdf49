#include "dem/diagnostics.hpp"

#include "core/parallel.hpp"
#include "dem/pair_terms.hpp"
#include "thermo/mixture.hpp"

#include <cmath>
#include <limits>

namespace shockdem::dem {

bool StrainShape::update(std::size_t n, const BondList& bonds) {
    if (n == elements_ && bonds.size() == bonds_ && bonds.ref_dx.data() == bond_data_) return false;
    const std::size_t nb = bonds.size();
    inv_ref_length2_.resize(nb);
    // B = sum dX dX^T per element, in bond order (each element's bonds in increasing index).
    std::vector<double> b11(n, 0.0), b12(n, 0.0), b22(n, 0.0), count(n, 0.0);
    for (std::size_t b = 0; b < nb; ++b) {
        const double dX = bonds.ref_dx[b], dY = bonds.ref_dy[b];
        inv_ref_length2_[b] = 1.0 / (dX * dX + dY * dY);
        for (const std::uint32_t k : {bonds.i[b], bonds.j[b]}) {
            b11[k] += dX * dX;
            b12[k] += dX * dY;
            b22[k] += dY * dY;
            count[k] += 1.0;
        }
    }
    inv_detB_.resize(n);
    inv_count_.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const double detB = b11[k] * b22[k] - b12[k] * b12[k], tr = b11[k] + b22[k];
        // Bonds that do not span 2D give no deformation gradient: J = 1.
        inv_detB_[k] = detB > 1e-8 * tr * tr ? 1.0 / detB : 0.0;
        inv_count_[k] = count[k] > 0.0 ? 1.0 / count[k] : 0.0;
    }
    elements_ = n;
    bonds_ = nb;
    bond_data_ = bonds.ref_dx.data();
    return true;
}

void VolumeRatioCalculator::compute(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J) {
    const std::size_t n = p.size();
    if (shape_.update(n, bonds)) index_.build(bonds.i, bonds.j, n);
    const double* x = p.x.data();
    const double* y = p.y.data();
    const double L = box.periodic_y ? box.Ly() : 0.0;
    const double halfL = box.periodic_y ? 0.5 * L : std::numeric_limits<double>::infinity();
    const double* inv_l2 = shape_.inv_ref_length2();
    const auto products = [&](std::uint32_t b, double* quad, double* s2) {
        const std::uint32_t i = bonds.i[b], j = bonds.j[b];
        const double dx = x[j] - x[i], dy = min_image_y(y[j] - y[i], L, halfL);
        strain_products(dx, dy, bonds.ref_dx[b], bonds.ref_dy[b], inv_l2[b], quad, s2);
    };
    J.resize(n);
    const long nl = static_cast<long>(n);
#pragma omp parallel for schedule(static) if (n >= min_parallel_elements())
    for (long kl = 0; kl < nl; ++kl) {
        const std::size_t k = static_cast<std::size_t>(kl);
        StrainSums a;
        double quad[4], s2;
        for (std::uint32_t q = index_.end_start[k]; q < index_.end_start[k + 1]; ++q) {
            products(PairIndex::pair_of(index_.ends[q]), quad, &s2);
            a.add(quad, s2);
        }
        J[k] = shape_.volume_ratio(k, a);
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
