#include "analysis/poly/boundary_statistics.hpp"

#include <cmath>
#include <limits>

namespace shockdem::analysis {

BoundaryStatistics boundary_statistics(std::span<const double> x, std::span<const double> lambda,
                                       std::span<const std::uint8_t> boundary, std::span<const double> distance_m,
                                       double shocked_below, double lambda_cut) {
    BoundaryStatistics s;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::size_t gb = 0;
    double d_tr = 0.0, d_sh = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const bool b = boundary[i] != 0, tr = lambda[i] > lambda_cut, sh = x[i] < shocked_below;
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
        }
    }
    std::size_t tr_gb_sh = 0, tr_in_sh = 0;
    for (std::size_t i = 0; i < x.size(); ++i)
        if (x[i] < shocked_below && lambda[i] > lambda_cut) (boundary[i] ? tr_gb_sh : tr_in_sh)++;
    auto ratio = [nan](double a, double b) { return b > 0 ? a / b : nan; };
    const double n = static_cast<double>(x.size());
    s.boundary_share_all = ratio(static_cast<double>(gb), n);
    s.boundary_share_shocked = ratio(static_cast<double>(s.shocked_boundary), static_cast<double>(s.shocked));
    s.boundary_share_transformed = ratio(static_cast<double>(s.transformed_boundary), static_cast<double>(s.transformed));
    s.transformed_fraction_boundary = ratio(static_cast<double>(tr_gb_sh), static_cast<double>(s.shocked_boundary));
    s.transformed_fraction_interior =
        ratio(static_cast<double>(tr_in_sh), static_cast<double>(s.shocked - s.shocked_boundary));
    s.mean_distance_transformed_m = ratio(d_tr, static_cast<double>(s.transformed));
    s.mean_distance_shocked_m = ratio(d_sh, static_cast<double>(s.shocked));
    return s;
}

} // namespace shockdem::analysis
