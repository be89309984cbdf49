#pragma once
// Exact solution of one element's kinetics ODEs over an interval spent on one branch (docs/model.md §4).
//
// On a fixed branch the right-hand side of the element's system does not depend on p or T:
//   dlambda/dt = r(lambda)                      (Eq. 11; r from ElementModel::rate)
//   d dT_irr/dt = q / c_v(lambda),  c_v(lambda) = c_parent + lambda (c_product - c_parent)   (mass average)
// with q constant over a mechanical step. Both integrate in closed form: lambda(s) is Eq. 11's exponential
// (first order) or logistic (second order), and since d dT_irr = q dlambda / (c_v(lambda) r(lambda)), the
// temperature increment is a sum of logarithms (partial fractions). Everything is written with expm1/log1p
// of the step's own small quantities (s / tau ~ 0.02 in the DEM), so a step of 1e-6 tau keeps full precision.
//
//   first order, forward   u = 1 - lambda decays: u1 = u0 e^{-s/tau}
//       dT1 - dT0 = (q / c_product) [ s + tau ln(c_v(lambda1) / c_v(lambda0)) ]
//   first order, reverse   lambda1 = lambda0 e^{-s/tau}
//       dT1 - dT0 = (q / c_parent)  [ s + tau ln(c_v(lambda1) / c_v(lambda0)) ]
//   second order, forward / reverse (sign sigma = +1 / -1): the logistic
//       lambda1 = lambda0 E / (1 - lambda0 + lambda0 E),  E = e^{sigma s/tau}
//       dT1 - dT0 = sigma q tau [ ln(lambda1/lambda0)/c_parent - ln((1-lambda1)/(1-lambda0))/c_product
//                                 - (dc / (c_parent c_product)) ln(c_v(lambda1)/c_v(lambda0)) ]
// (each first-order line is the s -> 0 limit-safe form of the same partial-fraction integral; derivations in
// docs/model.md §4). The caller keeps the branch fixed: it checks the thresholds at the interval's ends and
// that the bound the branch drives to is not reached inside it.
#include <cmath>

namespace shockdem::kinetics {

struct BranchState {
    double lambda = 0.0;
    double dT_irr_K = 0.0;
};

// c_parent, c_product: the phases' c_v [J/(kg K)]; s: the interval [s]; forward: the branch's direction.
inline BranchState first_order_branch_solution(double lambda0, double dT0_K, double s, double tau, double q_W_kg,
                                               double c_parent, double c_product, bool forward) {
    const double dc = c_product - c_parent;
    const double decay = -std::expm1(-s / tau);  // 1 - e^{-s/tau}, exact for small s
    // lambda1 - lambda0: towards 1 (forward) or 0 (reverse).
    const double dl = forward ? (1.0 - lambda0) * decay : -lambda0 * decay;
    const double c0 = c_parent + lambda0 * dc;
    const double c_target = forward ? c_product : c_parent;
    const double dT = q_W_kg / c_target * (s + tau * std::log1p(dc * dl / c0));
    return {lambda0 + dl, dT0_K + dT};
}

inline BranchState second_order_branch_solution(double lambda0, double dT0_K, double s, double tau, double q_W_kg,
                                                double c_parent, double c_product, bool forward) {
    const double sigma = forward ? 1.0 : -1.0;
    const double dc = c_product - c_parent;
    const double em1 = std::expm1(sigma * s / tau);  // E - 1
    const double grow = std::log1p(lambda0 * em1);    // ln(1 - lambda0 + lambda0 E)
    const double dl = lambda0 * (1.0 - lambda0) * em1 / (1.0 + lambda0 * em1);
    const double ln_ratio_lambda = sigma * s / tau - grow;  // ln(lambda1 / lambda0)
    const double ln_ratio_rest = -grow;                     // ln((1 - lambda1) / (1 - lambda0))
    const double c0 = c_parent + lambda0 * dc;
    const double ln_ratio_cv = std::log1p(dc * dl / c0);
    const double dT = sigma * q_W_kg * tau *
                      (ln_ratio_lambda / c_parent - ln_ratio_rest / c_product - dc / (c_parent * c_product) * ln_ratio_cv);
    return {lambda0 + dl, dT0_K + dT};
}

} // namespace shockdem::kinetics
