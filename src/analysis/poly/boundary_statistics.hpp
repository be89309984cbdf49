#pragma once
// Where the transformation starts in a polycrystal (the study's Fig. 9: "transformation starts at grain
// boundaries"): at one instant, the share of grain-boundary elements among the transformed ones (lambda > 0.5)
// against their share among all elements and among the elements the shock has reached (x below the front
// midline: a fair reference, since only those can transform), and the mean distance of transformed elements to
// the nearest grain boundary against that of all shocked elements. Pure arrays in, numbers out.
//
// Two refinements keep the comparison clean of the model's own interfaces:
//  - `counted` (optional, per element): only elements with counted = 1 enter any statistic. The caller leaves out
//    the wall layer and the first grain behind it: the wall layer is a grain of its own, so its interface with
//    the first grains is a band of boundary elements that the shock reaches first, which would bias an "early"
//    share toward boundaries whatever the kinetics does.
//  - the front band [band_lo, band_hi): the transformed fraction of boundary and of interior elements inside a
//    band around the front midline, where elements are being transformed now. Their ratio is the boundary
//    preference at the front (1: none); it follows the front away from the wall and needs no "early" instant.
#include <cstddef>
#include <cstdint>
#include <span>

namespace shockdem::analysis {

struct BoundaryStatistics {
    std::size_t transformed = 0, transformed_boundary = 0;
    std::size_t shocked = 0, shocked_boundary = 0, shocked_transformed = 0;
    double boundary_share_all = 0.0;              // GB elements / all (counted) elements
    double boundary_share_shocked = 0.0;          // GB elements / elements behind the midline
    double boundary_share_transformed = 0.0;      // GB elements / transformed elements (NaN if none)
    double transformed_fraction_boundary = 0.0;   // of the shocked GB elements, the transformed fraction
    double transformed_fraction_interior = 0.0;   // of the shocked interior elements, the transformed fraction
    double mean_distance_transformed_m = 0.0;     // mean distance to the nearest boundary, transformed (NaN if none)
    double mean_distance_shocked_m = 0.0;         // same over all shocked elements
    // Front band counts (boundary / interior elements in the band, and how many of them are transformed).
    std::size_t band_boundary = 0, band_boundary_transformed = 0;
    std::size_t band_interior = 0, band_interior_transformed = 0;
};

struct BoundaryStatisticsRegion {
    double shocked_below = 0.0;  // shocked: x < shocked_below (the front midline)
    double band_lo = 0.0, band_hi = 0.0;  // the front band (empty: no band counts)
    double lambda_cut = 0.5;     // the study's "transformed"
};

// counted: empty (every element) or one flag per element.
BoundaryStatistics boundary_statistics(std::span<const double> x, std::span<const double> lambda,
                                       std::span<const std::uint8_t> boundary, std::span<const double> distance_m,
                                       std::span<const std::uint8_t> counted, const BoundaryStatisticsRegion& region);

// The boundary preference at the front pooled over snapshots: (sum band_boundary_transformed / sum band_boundary)
// / (sum band_interior_transformed / sum band_interior); NaN when a sum of counts is zero.
struct FrontBandPooled {
    std::size_t boundary = 0, boundary_transformed = 0, interior = 0, interior_transformed = 0;
    void add(const BoundaryStatistics& s);
    double preference() const;
};

} // namespace shockdem::analysis
