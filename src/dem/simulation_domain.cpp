// The parts of a Simulation that serve a decomposition over processes (dem/domain.hpp): the whole model's cell-grid
// frame, and the element model's view of the owned elements (element_particles()): filled, handed the step's heating
// and J, and copied back to the owned slots and their ghosts.
#include "dem/simulation.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace shockdem::dem {

GridFrame Simulation::domain_frame() const {
    // The whole model's smallest x and y, largest y and radius: one reduction (min by negation).
    double v[4] = {std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest(),
                   std::numeric_limits<double>::lowest(), 0.0};
    for (std::size_t i = 0; i < p_.size(); ++i) {
        v[0] = std::max(v[0], -p_.x[i]);
        v[1] = std::max(v[1], -p_.y[i]);
        v[2] = std::max(v[2], p_.y[i]);
        v[3] = std::max(v[3], p_.radius[i]);
    }
    domain_->max_over_processes(v);
    return {true, -v[0], -v[1], v[2], v[3]};
}

void Simulation::fill_model_view() {
    // The element model's view: the owned elements as they are now (their slots after the last rehalo).
    Particles& v = model_view_;
    v.resize(owned_slots_.size());
    const auto to = v.double_arrays();
    const auto from = p_.double_arrays();
    for (std::size_t k = 0; k < owned_slots_.size(); ++k) {
        const std::size_t s = owned_slots_[k];
        for (std::size_t f = 0; f < to.size(); ++f) (*to[f])[k] = (*from[f])[s];
        v.body[k] = p_.body[s];
        v.grain[k] = p_.grain[s];
        v.id[k] = p_.id[s];
    }
}

void Simulation::publish_model_fields() {
    const Particles& v = model_view_;
    for (std::size_t k = 0; k < owned_slots_.size(); ++k) {
        const std::size_t s = owned_slots_[k];
        p_.lambda[s] = v.lambda[k];
        p_.radius[s] = v.radius[k];
        p_.temperature[s] = v.temperature[k];
        p_.pressure[s] = v.pressure[k];
        p_.thermal_pressure[s] = v.thermal_pressure[k];
    }
    std::vector<double>* pair_inputs[3] = {&p_.lambda, &p_.radius, &p_.temperature};  // mixed laws, rest lengths, heat
    domain_->update_ghosts(pair_inputs);
}

void Simulation::advance_owned_model(bool wants_J) {
    const std::size_t m = owned_slots_.size();
    Particles& v = model_view_;
    view_damping_.resize(m);
    view_J_.resize(wants_J ? m : 0);
    for (std::size_t k = 0; k < m; ++k) {
        const std::size_t s = owned_slots_[k];
        v.dissipated_power[k] = view_damping_[k] = p_.dissipated_power[s];
        v.dissipated_energy[k] = p_.dissipated_energy[s];
        v.heat_power[k] = p_.heat_power[s];
        if (wants_J) view_J_[k] = volume_ratio_[s];
    }
    model_->advance({time_, dt_, step_, box_, view_bonds_, view_contacts_, view_J_, view_damping_, {}}, v);
    publish_model_fields();
}

} // namespace shockdem::dem
