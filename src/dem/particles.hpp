#pragma once
// Particle (element) data of the DEM as a structure of arrays, SI units throughout.
//
// Layout: one std::vector per component, indexed by storage slot 0..size()-1. `id` is the stable element id
// (storage order may change later, e.g. a locality sort or MPI migration; output must use `id`). The arrays are
// 2D now; a z component would be three more arrays (z, vz, fz) and MPI ghost layers would be slots
// [n_owned, size()), so kernels loop over [0, size()) and integrators over [0, n_owned()). Today every slot is owned.
#include "core/heap_bytes.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace shockdem::dem {

struct Particles {
    // Kinematics [m, m/s] and the force of the last evaluation [N].
    std::vector<double> x, y;
    std::vector<double> vx, vy;
    std::vector<double> fx, fy;

    // Mass [kg] = rho0 * cell_area * h (spec §5: lattice/Voronoi cell area, not the disc area); constant.
    std::vector<double> mass;
    // Reference (initial) cell area [m^2] of the element; the current area is cell_area * J.
    std::vector<double> cell_area;
    // Current and initial radius [m]. The rest length of a pair is radius[i] + radius[j], so a radius change
    // (transformation, Eq. 12) acts through the pair law without touching it.
    std::vector<double> radius, radius0;

    std::vector<std::int32_t> body;   // rigid identity of a plate/specimen: bonds only form inside one body
    std::vector<std::int32_t> grain;  // crystallite index (output and grain statistics)
    std::vector<std::int64_t> id;     // stable element id

    // Per-element fields owned by the coupling (thermodynamics + kinetics); the mechanics only reads lambda
    // (force-parameter mixing) and writes dissipated_power / dissipated_energy.
    std::vector<double> lambda;             // product (epsilon) mass fraction
    std::vector<double> temperature;        // [K]
    std::vector<double> pressure;           // [Pa], written by diagnostics or by the coupling
    // [Pa] an isotropic element stress set by the element model (the coupling's thermal pressure, on top of the cold
    // stress of the pair laws); the mechanics applies it only when ElementModel::applies_thermal_pressure()
    // (thermal_pressure_forces.hpp). 0 by default.
    std::vector<double> thermal_pressure;
    std::vector<double> dissipated_power;   // [W] damping power of the last force evaluation, half of each pair's
    std::vector<double> dissipated_energy;  // [J] accumulated damping work, half of each pair's
    std::vector<double> heat_power;         // [W] heat conducted into the element at the last force evaluation
                                            // (pair conduction sub-model, heat_conduction.hpp; 0 when off)

    // Every per-element double array, in one order (resize, a decomposed simulation's records and views).
    std::array<std::vector<double>*, 17> double_arrays() {
        return {&x, &y, &vx, &vy, &fx, &fy, &mass, &cell_area, &radius, &radius0, &lambda, &temperature, &pressure,
                &thermal_pressure, &dissipated_power, &dissipated_energy, &heat_power};
    }
    std::array<const std::vector<double>*, 17> double_arrays() const {
        auto a = const_cast<Particles*>(this)->double_arrays();
        std::array<const std::vector<double>*, 17> c;
        for (std::size_t k = 0; k < a.size(); ++k) c[k] = a[k];
        return c;
    }

    std::size_t size() const { return x.size(); }
    std::size_t memory_bytes() const {
        return heap_bytes(x, y, vx, vy, fx, fy, mass, cell_area, radius, radius0, body, grain, id, lambda, temperature,
                          pressure, thermal_pressure, dissipated_power, dissipated_energy, heat_power);
    }
    std::size_t n_owned() const { return x.size(); }

    // Resizes every array (new slots zero, lambda 0, temperature 0, id 0).
    void resize(std::size_t n);
    void reserve(std::size_t n);

    // Appends one element; returns its slot. Radius0 = radius, force 0, dissipated 0.
    std::size_t add(double x, double y, double vx, double vy, double mass, double cell_area, double radius,
                    std::int32_t body, std::int32_t grain, std::int64_t id, double temperature_K);
};

} // namespace shockdem::dem
