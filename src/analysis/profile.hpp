#pragma once
// 1D profiles binned along x (the study's Fig. 2/6 style): for each bin of width `bin_m`, aligned to multiples
// of bin_m from x = 0 so bins stay fixed in space across snapshots, the mass-weighted mean particle velocity
// u_x, and the element means of sigma_xx, density and pressure, and the mass-weighted means of the epsilon mass
// fraction lambda and the temperature (lambda is a mass fraction, so its bin value is the bin's epsilon mass
// over its mass; for T the mass weight is the heat-capacity weight of elements of one material). Bins without
// elements hold NaN and count 0; lambda / temperature are NaN throughout when their spans are empty.
// Pure arrays in, arrays out: no file formats, no particles library.
#include <cstddef>
#include <span>
#include <vector>

namespace shockdem::analysis {

struct Profile {
    double time_s = 0.0;
    std::vector<double> x_m;            // bin centres
    std::vector<double> count;          // elements in the bin
    std::vector<double> up_m_s;         // mass-weighted mean x velocity
    std::vector<double> sigma_xx_Pa;    // mean, compression positive
    std::vector<double> density_kg_m3;  // mean of the elements' current densities
    std::vector<double> pressure_Pa;    // mean
    std::vector<double> lambda;         // mass-weighted mean epsilon mass fraction
    std::vector<double> temperature_K;  // mass-weighted mean
    std::size_t size() const { return x_m.size(); }
};

struct ElementColumns {
    std::span<const double> x, vx, mass, sigma_xx, density, pressure;
    std::span<const double> lambda, temperature;  // may be empty (not tracked): the profile's are then NaN
};

// Bins the elements with `include[i]` true (all when `include` is empty) over the x range they occupy.
Profile bin_along_x(const ElementColumns& e, double bin_m, double time_s, std::span<const bool> include = {});

} // namespace shockdem::analysis
