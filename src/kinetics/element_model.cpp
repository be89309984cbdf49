#include "kinetics/element_model.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

namespace shockdem::kinetics {

const char* branch_name(Branch b) {
    switch (b) {
    case Branch::Frozen: return "frozen";
    case Branch::Forward: return "forward";
    case Branch::Reverse: return "reverse";
    }
    return "?";
}

ElementModel::GibbsParameters ElementModel::gibbs_parameters(const thermo::Phase& ph) {
    const auto& d = ph.data();
    const auto& eos = ph.eos();
    return {d.H0_J_kg, d.S0_J_kgK, d.cv_J_kgK, d.gamma0, eos.V0_m3_kg, eos.B0_Pa, eos.beta, 1.0 / eos.beta,
            eos.beta * eos.V0_m3_kg * eos.B0_Pa / (eos.beta - 1.0)};
}

ElementModel::ElementModel(const thermo::TwoPhaseMaterial& material, thermo::KineticsOrder order, double T_initial_K)
    : material_(material), order_(order), second_(order == thermo::KineticsOrder::Second),
      bounds_(LambdaBounds::for_order(order)), T_initial_(T_initial_K), T0_data_(material.T0_K),
      dG_f_(material.thresholds.dG_forward_J_kg), dG_b_(material.thresholds.dG_reverse_J_kg),
      parent_(thermo::PhaseThermalParameters::of(material.parent)),
      product_(thermo::PhaseThermalParameters::of(material.product)), a_(gibbs_parameters(material.parent)),
      e_(gibbs_parameters(material.product)) {
    if (!(T_initial_K > 0.0) || !std::isfinite(T_initial_K))
        throw InputError(fmt::format("kinetics: initial temperature must be a positive number of kelvin (got {})", T_initial_K));
    if (!(dG_b_ < dG_f_))
        throw InputError(fmt::format("kinetics: the reverse threshold dG_b = {} J/g must lie below the forward threshold "
                                     "dG_f = {} J/g",
                                     dG_b_ / 1e3, dG_f_ / 1e3));
    if (!(material.transformation_speed_m_s > 0.0))
        throw InputError("kinetics: transformation speed v_m must be positive");
}

} // namespace shockdem::kinetics
