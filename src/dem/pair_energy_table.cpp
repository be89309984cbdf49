#include "dem/pair_energy_table.hpp"

namespace shockdem::dem {

PairEnergyTable::PairEnergyTable(const BondLaw& law) {
    std::visit([&](const auto& l) { build(l); }, law);
}

template <class Law>
void PairEnergyTable::build(const Law& law) {
    const std::size_t n_lam = law.lambda_intervals();
    nodes_ = n_lam + 1;
    q_min_ = kSMin * kSMin;
    const double q_max = kSMax * kSMax;
    const double dq = (q_max - q_min_) / static_cast<double>(kIntervals);
    inv_dq_ = 1.0 / dq;
    n_ = static_cast<double>(kIntervals);
    c_.resize(8 * nodes_ * kIntervals);
    std::vector<double> v(kIntervals + 1), d(kIntervals + 1);
    for (std::size_t m = 0; m < nodes_; ++m) {
        // Node lambdas k / N are exact in binary for the stack's power-of-two N; anything else lands within an ulp.
        const double lam = m == n_lam ? 1.0 : static_cast<double>(m) / static_cast<double>(n_lam);
        const auto q_at = [&](std::size_t j, double b) { return q_min_ + dq * (static_cast<double>(j) + b); };
        for (std::size_t j = 0; j <= kIntervals; ++j) {
            const double s = std::sqrt(q_at(j, 0.0));
            v[j] = law.energy(s, lam);
            d[j] = -law.eval(s, lam).phi / (2.0 * s) * dq;  // dPhi/db in the local coordinate
        }
        for (std::size_t k = 0; k < kIntervals; ++k) {
            double* c = &c_[8 * (m * kIntervals + k)];
            // Cubic Hermite on [0, 1]: p(b) = v0 + d0 b + (3 dv - 2 d0 - d1) b^2 + (d0 + d1 - 2 dv) b^3.
            const double v0 = v[k], v1 = v[k + 1], d0 = d[k], d1 = d[k + 1], dv = v1 - v0;
            c[0] = v0;
            c[1] = d0;
            c[2] = 3.0 * dv - 2.0 * d0 - d1;
            c[3] = d0 + d1 - 2.0 * dv;
            // The cubic through psi at b = 0, 1/3, 2/3, 1 (forward differences in u = 3 b, then powers of b).
            const double y0 = law.psi(q_at(k, 0.0), lam), y1 = law.psi(q_at(k, 1.0 / 3.0), lam),
                         y2 = law.psi(q_at(k, 2.0 / 3.0), lam), y3 = law.psi(q_at(k + 1, 0.0), lam);
            const double D1 = y1 - y0, D2 = y2 - 2.0 * y1 + y0, D3 = y3 - 3.0 * y2 + 3.0 * y1 - y0;
            c[4] = y0;
            c[5] = 3.0 * D1 - 1.5 * D2 + D3;
            c[6] = 4.5 * D2 - 4.5 * D3;
            c[7] = 4.5 * D3;
        }
    }
}

} // namespace shockdem::dem
