#include "dem/particles.hpp"

namespace shockdem::dem {

void Particles::resize(std::size_t n) {
    for (auto* v : double_arrays()) v->resize(n, 0.0);
    body.resize(n, 0);
    grain.resize(n, 0);
    id.resize(n, 0);
}

void Particles::reserve(std::size_t n) {
    for (auto* v : double_arrays()) v->reserve(n);
    body.reserve(n);
    grain.reserve(n);
    id.reserve(n);
}

std::size_t Particles::add(double x_, double y_, double vx_, double vy_, double mass_, double cell_area_, double radius_,
                           std::int32_t body_, std::int32_t grain_, std::int64_t id_, double temperature_K) {
    x.push_back(x_);
    y.push_back(y_);
    vx.push_back(vx_);
    vy.push_back(vy_);
    fx.push_back(0.0);
    fy.push_back(0.0);
    mass.push_back(mass_);
    cell_area.push_back(cell_area_);
    radius.push_back(radius_);
    radius0.push_back(radius_);
    body.push_back(body_);
    grain.push_back(grain_);
    id.push_back(id_);
    lambda.push_back(0.0);
    temperature.push_back(temperature_K);
    pressure.push_back(0.0);
    thermal_pressure.push_back(0.0);
    dissipated_power.push_back(0.0);
    dissipated_energy.push_back(0.0);
    heat_power.push_back(0.0);
    return x.size() - 1;
}

} // namespace shockdem::dem
