#pragma once
// The pair energy of a bond law as a function of q = (l / l0)^2, for the energy ledger of the element model
// (Simulation::account_model_work): each pair whose radius or lambda changed in a step needs its energy at the new
// and the old (l0, lambda) at fixed positions, and the law's own energy(s, lam) costs a square root, a division
// and, per lambda node, the spline primitive from three arrays. This table holds, per node of the law's lambda
// stack, Phi(q) = energy(sqrt q, lam_k) as cubic Hermite polynomials (four coefficients per interval, one cache
// line per lookup) through the law's energy and its exact derivative dPhi/dq = -phi(s) / (2 s); between nodes it
// interpolates linearly in lambda, the stack's own rule (bond_law.hpp), so it is the law's energy to the Hermite
// error. On 2048 intervals of q in [s_min^2, s_max^2] that error is h^4 max|d4Phi/dq4| / 384: ~0.3 Pa at the
// ~30 GPa shock states (q ~ 0.85) and ~3 Pa at s = 0.8, against Phi of 1e9-1e10 Pa: 1e-10 to 3e-10 relative,
// the size of the mismatch the force table already has with phi(s)/s (tested in tests/dem/test_bond_law.cpp).
// Outside the grid the law's own energy is used.
#include "dem/bond_law.hpp"

#include <cmath>
#include <cstddef>
#include <vector>

namespace shockdem::dem {

class PairEnergyTable {
public:
    static constexpr std::size_t kIntervals = 2048;
    PairEnergyTable() = default;
    template <class Law>
    PairEnergyTable(const Law& law, double s_min, double s_max);
    bool empty() const { return c_.empty(); }

    // Phi(q, lam) [Pa]: the pair energy is h l0^2 Phi. `law` is the law the table was built from (off the grid).
    template <class Law>
    double energy(const Law& law, double q, double lam) const {
        const double t = (q - q_min_) * inv_dq_;
        if (!(t >= 0.0 && t < n_)) return law.energy(std::sqrt(q), lam);
        const std::size_t k = static_cast<std::size_t>(t);
        const double b = t - static_cast<double>(k);
        if (lam == 0.0 || nodes_ == 1) return node(0, k, b);
        if (!(lam < 1.0)) return node(nodes_ - 1, k, b);
        const LambdaBracket br = bracket_lambda(lam, nodes_ - 1);
        const double lo = node(br.k, k, b);
        return br.w == 0.0 ? lo : lerp_lambda(lo, node(br.k + 1, k, b), br.w);
    }

private:
    double node(std::size_t m, std::size_t k, double b) const {
        const double* c = &c_[4 * (m * kIntervals + k)];
        return c[0] + b * (c[1] + b * (c[2] + b * c[3]));
    }
    double q_min_ = 0.0, inv_dq_ = 0.0, n_ = 0.0;
    std::size_t nodes_ = 0;
    std::vector<double> c_;  // per node, per interval: Hermite coefficients in the local coordinate b in [0, 1)
};

template <class Law>
PairEnergyTable::PairEnergyTable(const Law& law, double s_min, double s_max) {
    const std::size_t n_lam = law.lambda_intervals();
    nodes_ = n_lam + 1;
    q_min_ = s_min * s_min;
    const double q_max = s_max * s_max;
    const double dq = (q_max - q_min_) / static_cast<double>(kIntervals);
    inv_dq_ = 1.0 / dq;
    n_ = static_cast<double>(kIntervals);
    c_.resize(4 * nodes_ * kIntervals);
    std::vector<double> v(kIntervals + 1), d(kIntervals + 1);
    for (std::size_t m = 0; m < nodes_; ++m) {
        // Node lambdas k / N are exact in binary for the stack's power-of-two N; anything else lands within an ulp.
        const double lam = m == n_lam ? 1.0 : static_cast<double>(m) / static_cast<double>(n_lam);
        for (std::size_t j = 0; j <= kIntervals; ++j) {
            const double q = q_min_ + dq * static_cast<double>(j);
            const double s = std::sqrt(q);
            v[j] = law.energy(s, lam);
            d[j] = -law.eval(s, lam).phi / (2.0 * s) * dq;  // dPhi/db in the local coordinate
        }
        for (std::size_t k = 0; k < kIntervals; ++k) {
            // Cubic Hermite on [0, 1]: p(b) = v0 + d0 b + (3 dv - 2 d0 - d1) b^2 + (d0 + d1 - 2 dv) b^3.
            const double v0 = v[k], v1 = v[k + 1], d0 = d[k], d1 = d[k + 1], dv = v1 - v0;
            double* c = &c_[4 * (m * kIntervals + k)];
            c[0] = v0;
            c[1] = d0;
            c[2] = 3.0 * dv - 2.0 * d0 - d1;
            c[3] = d0 + d1 - 2.0 * dv;
        }
    }
}

} // namespace shockdem::dem
