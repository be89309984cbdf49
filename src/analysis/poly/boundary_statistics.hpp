#pragma once
// Where the transformation starts in a polycrystal (the study's Fig. 9: "transformation starts at grain
// boundaries"): at one instant, the share of grain-boundary elements among the transformed ones (lambda > 0.5)
// against their share among all elements and among the elements the shock has reached (x below the front
// midline: a fair reference, since only those can transform), and the mean distance of transformed elements to
// the nearest grain boundary against that of all shocked elements. Pure arrays in, numbers out.
#include <cstddef>
#include <cstdint>
#include <span>

namespace shockdem::analysis {

struct BoundaryStatistics {
    std::size_t transformed = 0, transformed_boundary = 0;
    std::size_t shocked = 0, shocked_boundary = 0, shocked_transformed = 0;
    double boundary_share_all = 0.0;              // GB elements / all elements
    double boundary_share_shocked = 0.0;          // GB elements / elements behind the midline
    double boundary_share_transformed = 0.0;      // GB elements / transformed elements (NaN if none)
    double transformed_fraction_boundary = 0.0;   // of the shocked GB elements, the transformed fraction
    double transformed_fraction_interior = 0.0;   // of the shocked interior elements, the transformed fraction
    double mean_distance_transformed_m = 0.0;     // mean distance to the nearest boundary, transformed (NaN if none)
    double mean_distance_shocked_m = 0.0;         // same over all shocked elements
};

// lambda_cut: the study's "transformed" (0.5); shocked: x < shocked_below (the front midline).
BoundaryStatistics boundary_statistics(std::span<const double> x, std::span<const double> lambda,
                                       std::span<const std::uint8_t> boundary, std::span<const double> distance_m,
                                       double shocked_below, double lambda_cut = 0.5);

} // namespace shockdem::analysis
