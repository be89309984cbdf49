#pragma once
// The pair energy and force of a bond law as functions of q = (l / l0)^2, for the energy ledger of the element
// model (Simulation::account_model_work): each pair whose radius or lambda changed in a step needs its energy and
// force at the new and the old (l0, lambda) at fixed positions, and the law's own energy(s, lam) costs a square
// root, a division and, per lambda node, the spline primitive from three arrays, its psi(q, lam) a second lookup.
// This table holds, per node of the law's lambda stack and per interval of one uniform grid in q, both as cubics
// in the local coordinate (eight coefficients: one cache line per node and lookup); between nodes it interpolates
// linearly in lambda, the stack's own rule (bond_law.hpp). The grid spans s = 0.7-1.25 (q = 0.49-1.5625; beyond
// V/V0 ~ 0.5 and beyond bond breaking the law itself answers) on 2048 intervals (h = 5.2e-4), 4.3 MB for the
// 33 nodes of the default stack, built on first use:
//  - Energy Phi(q) = energy(sqrt q, lam_k): cubic Hermite through the law's energy and its exact derivative
//    dPhi/dq = -phi(s) / (2 s). Error h^4 max|Phi^(4)| / 384: ~0.03 Pa at the ~30 GPa shock states (q ~ 0.85),
//    ~0.3 Pa at s = 0.8, against Phi of 1e8-1e10 Pa.
//  - Force psi(q): the cubic through the law's psi at four points per interval. The law's psi is itself a cubic
//    spline on a finer or coarser grid; the interpolation error is h^4 max|psi^(4)| / 384 ~ 0.1 Pa plus, where a
//    knot of the law's grid falls inside an interval, ~h^3 h_law |psi^(4)| / 100 ~ 0.02 Pa, against psi of
//    1e9-1e11 Pa: ~1e-11 relative, a tenth of the 1e-10 by which the law's force table differs from phi(s)/s.
// Tested against both laws in tests/dem/test_pair_energy_table.cpp.
#include "dem/bond_law.hpp"

#include <cmath>
#include <cstddef>
#include <variant>
#include <vector>

namespace shockdem::dem {

class PairEnergyTable {
public:
    static constexpr std::size_t kIntervals = 2048;
    static constexpr double kSMin = 0.7, kSMax = 1.25;
    PairEnergyTable() = default;
    // Built in its own translation unit (pair_energy_table.cpp): instantiated next to the force loop, the extra
    // calls of law.psi made GCC stop inlining psi there (+25 % instructions in the loop).
    explicit PairEnergyTable(const BondLaw& law);
    bool empty() const { return c_.empty(); }

    // Phi(q, lam) [Pa] (the pair energy is h l0^2 Phi) and psi(q, lam) [Pa] (F / l = h psi). `law` is the law the
    // table was built from (answers off the grid).
    template <class Law>
    void evaluate(const Law& law, double q, double lam, double& phi_energy, double& psi) const {
        const double t = (q - q_min_) * inv_dq_;
        if (!(t >= 0.0 && t < n_)) {
            phi_energy = law.energy(std::sqrt(q), lam);
            psi = law.psi(q, lam);
            return;
        }
        const std::size_t k = static_cast<std::size_t>(t);
        const double b = t - static_cast<double>(k);
        if (lam == 0.0 || nodes_ == 1) return node(0, k, b, phi_energy, psi);
        if (!(lam < 1.0)) return node(nodes_ - 1, k, b, phi_energy, psi);
        const LambdaBracket br = bracket_lambda(lam, nodes_ - 1);
        node(br.k, k, b, phi_energy, psi);
        if (br.w == 0.0) return;
        double e1, p1;
        node(br.k + 1, k, b, e1, p1);
        phi_energy = lerp_lambda(phi_energy, e1, br.w);
        psi = lerp_lambda(psi, p1, br.w);
    }
    std::size_t bytes() const { return sizeof(double) * c_.size(); }
    // What a vector kernel needs to do evaluate()'s lookup itself (simd_kernels.hpp, ledger_pairs_avx512).
    struct View {
        const double* c;  // per node, per interval: 8 coefficients
        double q_min, inv_dq, n;
        std::size_t nodes, intervals;
    };
    View view() const { return {c_.data(), q_min_, inv_dq_, n_, nodes_, kIntervals}; }

private:
    template <class Law>
    void build(const Law& law);
    void node(std::size_t m, std::size_t k, double b, double& e, double& f) const {
        const double* c = &c_[8 * (m * kIntervals + k)];
        e = c[0] + b * (c[1] + b * (c[2] + b * c[3]));
        f = c[4] + b * (c[5] + b * (c[6] + b * c[7]));
    }
    double q_min_ = 0.0, inv_dq_ = 0.0, n_ = 0.0;
    std::size_t nodes_ = 0;
    // per node, per interval: energy and force cubics in the local coordinate b in [0, 1)
    std::vector<double> c_;
};

} // namespace shockdem::dem
