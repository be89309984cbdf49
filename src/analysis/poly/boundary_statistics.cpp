#include "analysis/poly/boundary_statistics.hpp"

#include <cmath>
#include <limits>

namespace shockdem::analysis {

namespace {
double ratio(double a, double b) { return b > 0 ? a / b : std::numeric_limits<double>::quiet_NaN(); }
double ratio(std::size_t a, std::size_t b) { return ratio(static_cast<double>(a), static_cast<double>(b)); }
} // namespace

BoundaryStatistics boundary_statistics(std::span<const double> x, std::span<const double> lambda,
                                       std::span<const std::uint8_t> boundary, std::span<const double> distance_m,
                                       std::span<const std::uint8_t> counted, const BoundaryStatisticsRegion& r) {
    BoundaryStatistics s;
    std::size_t n = 0, gb = 0, tr_gb_sh = 0, tr_in_sh = 0;
    double d_tr = 0.0, d_sh = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (!counted.empty() && !counted[i]) continue;
        const bool b = boundary[i] != 0, tr = lambda[i] > r.lambda_cut, sh = x[i] < r.shocked_below;
        ++n;
        gb += b;
        if (tr) {
            ++s.transformed;
            s.transformed_boundary += b;
            d_tr += distance_m[i];
        }
        if (sh) {
            ++s.shocked;
            s.shocked_boundary += b;
            s.shocked_transformed += tr;
            d_sh += distance_m[i];
            if (tr) (b ? tr_gb_sh : tr_in_sh)++;
        }
        if (x[i] >= r.band_lo && x[i] < r.band_hi) {
            if (b) {
                ++s.band_boundary;
                s.band_boundary_transformed += tr;
            } else {
                ++s.band_interior;
                s.band_interior_transformed += tr;
            }
        }
    }
    s.boundary_share_all = ratio(gb, n);
    s.boundary_share_shocked = ratio(s.shocked_boundary, s.shocked);
    s.boundary_share_transformed = ratio(s.transformed_boundary, s.transformed);
    s.transformed_fraction_boundary = ratio(tr_gb_sh, s.shocked_boundary);
    s.transformed_fraction_interior = ratio(tr_in_sh, s.shocked - s.shocked_boundary);
    s.mean_distance_transformed_m = ratio(d_tr, static_cast<double>(s.transformed));
    s.mean_distance_shocked_m = ratio(d_sh, static_cast<double>(s.shocked));
    return s;
}

void FrontBandPooled::add(const BoundaryStatistics& s) {
    boundary += s.band_boundary;
    boundary_transformed += s.band_boundary_transformed;
    interior += s.band_interior;
    interior_transformed += s.band_interior_transformed;
}

double FrontBandPooled::preference() const {
    // Plain division once both populations exist: no interior element transformed while boundary ones did is an
    // infinite preference, not a missing value.
    if (boundary == 0 || interior == 0) return std::numeric_limits<double>::quiet_NaN();
    return (static_cast<double>(boundary_transformed) / static_cast<double>(boundary)) /
           (static_cast<double>(interior_transformed) / static_cast<double>(interior));
}

} // namespace shockdem::analysis
