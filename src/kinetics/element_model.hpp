#pragma once
// The per-element transformation model (spec §2-3; study Eqs. 2, 3, 8-11): what one element's state
// (lambda, dT_irr) does under a pressure p and a heating power per mass q. No geometry, no particles: the DEM
// gives p and q, this answers T, dG, the branch and the rates. Header-only inline hot path: the CVODE
// callbacks call it once per evaluation.
//
//   T      = T_r(p, lambda) + dT_irr                          (Eq. 2, T_r from thermo/mixture_rules.hpp)
//   dG     = G_parent(p, T) - G_product(p, T)                 (Eqs. 8-10)
//   branch = Forward if dG > dG_f, Reverse if dG < dG_b, Frozen otherwise
//   dlambda/dt (Eq. 11), tau = d / v_m:
//              first order                       second order
//   Forward    (1 - lambda)/tau                  lambda (1 - lambda)/tau,   0 once lambda >= lambda_max
//   Reverse    -lambda/tau (mirror law)          -lambda (1 - lambda)/tau,  0 once lambda <= lambda_min
//   Frozen     0                                 0
//   d dT_irr/dt = q / c_v(lambda)                                             (Eqs. 5-7 as a rate)
// The reverse law is the forward law mirrored under lambda -> 1 - lambda (docs/model.md §3): the same
// relaxation time, driving the element back to the parent phase.
#include "thermo/mixture_rules.hpp"
#include "thermo/two_phase.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

namespace shockdem::kinetics {

enum class Branch : std::uint8_t { Frozen = 0, Forward = 1, Reverse = 2 };
const char* branch_name(Branch b);

// Bounds and start value of lambda for each order (spec §3, Eq. 11).
struct LambdaBounds {
    double min = 0.0, max = 1.0, initial = 0.0;
    static LambdaBounds for_order(thermo::KineticsOrder order) {
        if (order == thermo::KineticsOrder::Second) return {1.0e-3, 0.999, 1.0e-3};
        return {0.0, 1.0, 0.0};
    }
};

class ElementModel {
public:
    // T_initial_K: the elements' initial temperature (T0 of Eq. 3); the phase data keep their own reference
    // temperature (material.T0_K) in Eqs. 9-10.
    ElementModel(const thermo::TwoPhaseMaterial& material, thermo::KineticsOrder order, double T_initial_K);

    const thermo::TwoPhaseMaterial& material() const { return material_; }
    thermo::KineticsOrder order() const { return order_; }
    const LambdaBounds& bounds() const { return bounds_; }
    double T_initial() const { return T_initial_; }
    double dG_forward() const { return dG_f_; }
    double dG_reverse() const { return dG_b_; }
    double relaxation_time(double diameter_m) const { return diameter_m / material_.transformation_speed_m_s; }

    double reversible_temperature(double p_Pa, double lambda) const {
        // A pure phase uses its own parameters (Eq. 3 with x^(1/beta) as in its Gibbs energy, so the fused
        // driving_force below gives the same bits); a mixed element the mass-averaged ones.
        if (lambda == 0.0) return pure_isentrope(a_, power(a_, p_Pa));
        if (lambda == 1.0) return pure_isentrope(e_, power(e_, p_Pa));
        return thermo::mixture_isentrope_temperature(parent_, product_, p_Pa, lambda, T_initial_);
    }
    double temperature(double p_Pa, double lambda, double dT_irr_K) const {
        return reversible_temperature(p_Pa, lambda) + dT_irr_K;
    }
    double cv(double lambda) const { return thermo::mixture_cv(parent_, product_, lambda); }
    double cv_derivative() const { return thermo::mixture_cv_derivative(parent_, product_); }

    // dG = G_parent - G_product at (p, T): the same Eqs. 9-10 as thermo::Phase, with each phase's
    // x^(1/beta) computed once (x^(1 - 1/beta) = x / x^(1/beta)); tests check it against Phase::gibbs.
    double gibbs_difference(double p_Pa, double T_K) const {
        const double lnT = std::log(T_K / T0_data_);
        return gibbs(a_, p_Pa, T_K, lnT) - gibbs(e_, p_Pa, T_K, lnT);
    }
    double driving_force(double p_Pa, double lambda, double dT_irr_K) const {
        return gibbs_difference(p_Pa, temperature(p_Pa, lambda, dT_irr_K));
    }
    // The same, also handing back the temperature it was evaluated at (callers that need both pay once). For a
    // pure phase, T_r's x^(1/beta) is that phase's Gibbs-energy power at the same p: computed once (two pow
    // calls instead of three).
    double driving_force(double p_Pa, double lambda, double dT_irr_K, double& T_K) const {
        if (lambda == 0.0 || lambda == 1.0) {
            const double sa = power(a_, p_Pa), se = power(e_, p_Pa);
            T_K = (lambda == 0.0 ? pure_isentrope(a_, sa) : pure_isentrope(e_, se)) + dT_irr_K;
            const double lnT = std::log(T_K / T0_data_);
            return gibbs(a_, p_Pa, T_K, lnT, sa) - gibbs(e_, p_Pa, T_K, lnT, se);
        }
        T_K = temperature(p_Pa, lambda, dT_irr_K);
        return gibbs_difference(p_Pa, T_K);
    }

    Branch classify(double dG_J_kg) const {
        if (dG_J_kg > dG_f_) return Branch::Forward;
        if (dG_J_kg < dG_b_) return Branch::Reverse;
        return Branch::Frozen;
    }

    // dlambda/dt on a branch, and its derivative with respect to lambda (the Jacobian entry).
    double rate(Branch b, double lambda, double tau_s) const {
        switch (b) {
        case Branch::Forward:
            if (lambda >= bounds_.max) return 0.0;
            return (second_ ? lambda * (1.0 - lambda) : 1.0 - lambda) / tau_s;
        case Branch::Reverse:
            if (lambda <= bounds_.min) return 0.0;
            return -(second_ ? lambda * (1.0 - lambda) : lambda) / tau_s;
        case Branch::Frozen: break;
        }
        return 0.0;
    }
    double rate_derivative(Branch b, double lambda, double tau_s) const {
        switch (b) {
        case Branch::Forward:
            if (lambda >= bounds_.max) return 0.0;
            return (second_ ? 1.0 - 2.0 * lambda : -1.0) / tau_s;
        case Branch::Reverse:
            if (lambda <= bounds_.min) return 0.0;
            return (second_ ? 2.0 * lambda - 1.0 : -1.0) / tau_s;
        case Branch::Frozen: break;
        }
        return 0.0;
    }
    // True when lambda cannot move on this branch (frozen, or at the bound the branch drives towards).
    bool kinetics_at_rest(Branch b, double lambda) const {
        return b == Branch::Frozen || (b == Branch::Forward && lambda >= bounds_.max) ||
               (b == Branch::Reverse && lambda <= bounds_.min);
    }

private:
    struct GibbsParameters {
        double H0, S0, cv, gamma0, V0, B0, beta, inv_beta, pv_coefficient;  // pv = beta V0 B0 / (beta - 1)
    };
    static GibbsParameters gibbs_parameters(const thermo::Phase& ph);
    // x^(1/beta) with x = p / B0 + 1 (Eqs. 3, 9, 10).
    static double power(const GibbsParameters& g, double p) { return std::pow(p / g.B0 + 1.0, g.inv_beta); }
    // Eq. 3 for a pure phase from its power s = x^(1/beta).
    double pure_isentrope(const GibbsParameters& g, double s) const { return T_initial_ * std::exp(g.gamma0 * (s - 1.0)); }
    double gibbs(const GibbsParameters& g, double p, double T, double lnT) const { return gibbs(g, p, T, lnT, power(g, p)); }
    double gibbs(const GibbsParameters& g, double p, double T, double lnT, double s) const {
        const double x = p / g.B0 + 1.0;
        const double H = g.H0 + g.cv * (T - T0_data_) - g.gamma0 * g.cv * T0_data_ * (s - 1.0) +
                         g.pv_coefficient * (x / s - 1.0);
        const double S = g.S0 + g.cv * lnT - g.gamma0 * g.cv * (s - 1.0);
        return H - T * S;
    }

    thermo::TwoPhaseMaterial material_;
    thermo::KineticsOrder order_;
    bool second_;
    LambdaBounds bounds_;
    double T_initial_;
    double T0_data_;
    double dG_f_, dG_b_;
    thermo::PhaseThermalParameters parent_, product_;
    GibbsParameters a_, e_;
};

} // namespace shockdem::kinetics
