#include "dem/strain.hpp"

#include "core/parallel.hpp"
#include "dem/pair_terms.hpp"
#include "dem/simd_kernels.hpp"

#include <algorithm>
#include <limits>

namespace shockdem::dem {

void StrainShape::take(std::size_t k, const BondList& bonds, const PairIndex& index) {
    double b11 = 0.0, b12 = 0.0, b22 = 0.0, count = 0.0;
    for (std::uint32_t q = index.end_start[k]; q < index.end_start[k + 1]; ++q) {
        const std::uint32_t b = PairIndex::pair_of(index.ends[q]);
        if (bonds.is_dead(b)) continue;  // broken, not yet removed: absent
        const double dX = bonds.ref_dx[b], dY = bonds.ref_dy[b];  // the same products from either end
        b11 += dX * dX;
        b12 += dX * dY;
        b22 += dY * dY;
        count += 1.0;
    }
    const double detB = b11 * b22 - b12 * b12, tr = b11 + b22;
    // Bonds that do not span 2D give no deformation gradient: J = 1.
    inv_detB_[k] = detB > 1e-8 * tr * tr ? 1.0 / detB : 0.0;
    inv_count_[k] = count > 0.0 ? 1.0 / count : 0.0;
}

void StrainShape::update(std::size_t n, const BondList& bonds, const PairIndex& index) {
    if (n == elements_ && bonds.size() == bonds_ && bonds.ref_dx.data() == bond_data_) return;
    inv_detB_.resize(n);
    inv_count_.resize(n);
    for (std::size_t k = 0; k < n; ++k) take(k, bonds, index);
    elements_ = n;
    bonds_ = bonds.size();
    bond_data_ = bonds.ref_dx.data();
}

void StrainShape::bonds_removed(const BondList& bonds, const PairIndex& index, const std::vector<std::uint32_t>& elements) {
    if (elements_ == 0 || bonds.ref_dx.data() != bond_data_) return;  // never taken, or another list: update() takes it
    for (const std::uint32_t k : elements) take(k, bonds, index);
    bonds_ = bonds.size();
}

void VolumeRatioCalculator::compute(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J) {
    const std::size_t n = p.size(), nb = bonds.size();
    const bool own_index = bonds.index.end_start.size() != n + 1 || bonds.index.ends.size() != 2 * nb;
    if (own_index) index_.build(bonds.i, bonds.j, n);  // a list without its index (a one-off call): build one
    const PairIndex& index = own_index ? index_ : bonds.index;
    shape_.update(n, bonds, index);
    quad_.resize(4 * nb);
    s2_.resize(nb);
    J.resize(n);
    const bool keep = keep_;
    if (keep) {
        sums_.resize(n);
        form_.resize(n);
    }
    StrainSums* sums = sums_.data();
    StrainShape::Form* form = form_.data();
    const double L = box.periodic_y ? box.Ly() : 0.0;
    const double halfL = box.periodic_y ? 0.5 * L : std::numeric_limits<double>::infinity();
    const detail::StrainPassArgs a{bonds.i.data(), bonds.j.data(), p.x.data(), p.y.data(), L, halfL,
                                   bonds.ref_dx.data(), bonds.ref_dy.data(), quad_.data(), s2_.data()};
    const bool simd = detail::simd_bond_pass_available();  // the same bits either way (simd_kernels.hpp)
    constexpr std::size_t kChunk = 256;
    const long nchunks = static_cast<long>((nb + kChunk - 1) / kChunk);
    const long nl = static_cast<long>(n);
    const std::uint32_t* end_start = index.end_start.data();
    const std::uint32_t* ends = index.ends.data();
#pragma omp parallel if (n >= min_parallel_elements())
    {
#pragma omp for schedule(static)
        for (long c = 0; c < nchunks; ++c) {
            const std::size_t lo = kChunk * static_cast<std::size_t>(c), hi = std::min(nb, lo + kChunk);
            if (simd) {
                detail::strain_pass_avx512(a, lo, hi);
                continue;
            }
            for (std::size_t e = lo; e < hi; ++e) {
                const std::uint32_t i = a.I[e], j = a.J[e];
                const double dx = a.x[j] - a.x[i], dy = min_image_y(a.y[j] - a.y[i], L, halfL);
                strain_products(dx, dy, a.ref_dx[e], a.ref_dy[e], a.quad + 4 * e, a.s2 + e);
            }
        }
        // (the implicit barrier of the loop above: every product is written before it is summed)
        // A dead bond's products are zero: its elements' sums are those without it, to the bit (pairs.hpp).
        if (!bonds.dead.empty()) {
#pragma omp single
            for (const std::uint32_t e : bonds.dead) {
                std::fill_n(a.quad + 4 * std::size_t{e}, 4, 0.0);
                a.s2[e] = 0.0;
            }
        }
#pragma omp for schedule(static)
        for (long kl = 0; kl < nl; ++kl) {
            const std::size_t k = static_cast<std::size_t>(kl);
            StrainSums s;
            for (std::uint32_t q = end_start[k]; q < end_start[k + 1]; ++q) {
                const std::uint32_t e = PairIndex::pair_of(ends[q]);
                s.add(a.quad + 4 * e, a.s2[e]);
            }
            if (keep) {
                J[k] = shape_.volume_ratio(k, s, form[k]);
                sums[k] = s;
            } else {
                J[k] = shape_.volume_ratio(k, s);
            }
        }
    }
}

} // namespace shockdem::dem
