#include "dem/diagnostics.hpp"

#include "core/parallel.hpp"
#include "thermo/mixture.hpp"

#include <omp.h>

#include <cmath>
#include <limits>

namespace shockdem::dem {

void VolumeRatioCalculator::compute(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J) {
    const std::size_t n = p.size();
    // The reference sums B = sum dX dX^T, the bond counts and the reference lengths depend on the bond list only:
    // taken when it changes (bonds only ever break, which shortens the list; a rebuilt list is a new allocation).
    if (n != ref_elements_ || bonds.size() != ref_bonds_ || bonds.ref_dx.data() != ref_data_) {
        // Per element: B11, B12, B22 and the bond count, summed in a (reused) Sums array.
        a_.assign(n, Sums{});
        inv_ref_length2_.resize(bonds.size());
        for (std::size_t b = 0; b < bonds.size(); ++b) {
            const double dX = bonds.ref_dx[b], dY = bonds.ref_dy[b];
            inv_ref_length2_[b] = 1.0 / (dX * dX + dY * dY);
            for (const std::uint32_t k : {bonds.i[b], bonds.j[b]}) {
                Sums& r = a_[k];
                r.a11 += dX * dX;
                r.a12 += dX * dY;
                r.a22 += dY * dY;
                r.s2 += 1.0;
            }
        }
        inv_detB_.resize(n);
        inv_count_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const Sums& r = a_[i];
            const double detB = r.a11 * r.a22 - r.a12 * r.a12, tr = r.a11 + r.a22;
            // Bonds that do not span 2D give no deformation gradient: J = 1.
            inv_detB_[i] = detB > 1e-8 * tr * tr ? 1.0 / detB : 0.0;
            inv_count_[i] = r.s2 > 0.0 ? 1.0 / r.s2 : 0.0;
        }
        first_.assign(n + 1, 0);
        for (const std::uint32_t i : bonds.i) ++first_[i + 1];
        for (std::size_t k = 0; k < n; ++k) first_[k + 1] += first_[k];
        second_.build(bonds.j, n);
        ref_elements_ = n;
        ref_bonds_ = bonds.size();
        ref_data_ = bonds.ref_dx.data();
    }
    // A = sum dx dX^T and sum s^2, one element's sums adjacent (one cache line per bond end). A bond seen from either
    // end gives the same products.
    const double* x = p.x.data();
    const double* y = p.y.data();
    const auto add_bond = [&](std::size_t b, Sums& a) {
        const std::uint32_t i = bonds.i[b], j = bonds.j[b];
        const double dx = x[j] - x[i], dy = box.min_image_dy(y[j] - y[i]);
        const double dX = bonds.ref_dx[b], dY = bonds.ref_dy[b];
        a.a11 += dx * dX;
        a.a12 += dx * dY;
        a.a21 += dy * dX;
        a.a22 += dy * dY;
        a.s2 += (dx * dx + dy * dy) * inv_ref_length2_[b];
    };
    const bool par = n >= min_parallel_elements() && omp_get_max_threads() > 1;
    const long nl = static_cast<long>(n);
    if (par) {
        // Each element gathers its bonds in increasing index: those where it is second (their first element is
        // lower, so they come first in a list sorted by i), then its own. Every bond is evaluated from both ends.
#pragma omp parallel for schedule(static)
        for (long kl = 0; kl < nl; ++kl) {
            const std::size_t k = static_cast<std::size_t>(kl);
            Sums a{};
            for (std::uint32_t q = second_.start[k]; q < second_.start[k + 1]; ++q) add_bond(second_.pair[q], a);
            for (std::uint32_t b = first_[k]; b < first_[k + 1]; ++b) add_bond(b, a);
            a_[k] = a;
        }
    } else {
        // Serial: each bond evaluated once and added to both ends, in bond order.
        a_.assign(n, Sums{});
        for (std::size_t b = 0; b < bonds.size(); ++b) {
            Sums t{};
            add_bond(b, t);
            for (const std::uint32_t k : {bonds.i[b], bonds.j[b]}) {
                Sums& a = a_[k];
                a.a11 += t.a11;
                a.a12 += t.a12;
                a.a21 += t.a21;
                a.a22 += t.a22;
                a.s2 += t.s2;
            }
        }
    }
    J.resize(n);
#pragma omp parallel for schedule(static) if (par)
    for (long il = 0; il < nl; ++il) {
        const std::size_t i = static_cast<std::size_t>(il);
        const Sums& a = a_[i];
        J[i] = inv_detB_[i] != 0.0 ? (a.a11 * a.a22 - a.a12 * a.a21) * inv_detB_[i] : 1.0;
        // Non-affine neighbourhood (see diagnostics.hpp): the bonds kept their lengths but rotated.
        if (inv_count_[i] != 0.0) {
            const double iso = a.s2 * inv_count_[i];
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
