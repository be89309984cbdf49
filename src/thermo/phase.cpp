#include "thermo/phase.hpp"

#include <cmath>

namespace shockdem::thermo {

Phase::Phase(PhaseData data, double T0_K)
    : data_(std::move(data)), T0_(T0_K),
      eos_(MurnaghanEos::from_bulk_modulus(data_.rho0_kg_m3, data_.KT_Pa, data_.beta)) {}

double Phase::enthalpy(double p, double T) const {
    const double x = eos_.x(p);
    const double b = data_.beta;
    return data_.H0_J_kg + data_.cv_J_kgK * (T - T0_) -
           data_.gamma0 * data_.cv_J_kgK * T0_ * (std::pow(x, 1.0 / b) - 1.0) +
           b * eos_.V0_m3_kg * eos_.B0_Pa / (b - 1.0) * (std::pow(x, 1.0 - 1.0 / b) - 1.0);
}

double Phase::entropy(double p, double T) const {
    const double x = eos_.x(p);
    return data_.S0_J_kgK + data_.cv_J_kgK * std::log(T / T0_) -
           data_.gamma0 * data_.cv_J_kgK * (std::pow(x, 1.0 / data_.beta) - 1.0);
}

double Phase::gibbs(double p, double T) const { return enthalpy(p, T) - T * entropy(p, T); }

double Phase::gibbs_volume(double p, double T) const {
    const double x = eos_.x(p);
    const double b = data_.beta;
    return eos_.volume(p) + (T - T0_) * data_.gamma0 * data_.cv_J_kgK * std::pow(x, 1.0 / b - 1.0) / (b * eos_.B0_Pa);
}

double Phase::isentrope_temperature(double p) const {
    return T0_ * std::exp(data_.gamma0 * (std::pow(eos_.x(p), 1.0 / data_.beta) - 1.0));
}

} // namespace shockdem::thermo
