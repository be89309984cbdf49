#include "analysis/poly/pressure_lambda.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shockdem::analysis {

PressureLambdaCurve pressure_lambda_curve(const std::vector<PressureLambdaPoint>& points, double bin_Pa,
                                          double lambda_onset) {
    PressureLambdaCurve c;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    c.critical_pressure_Pa = nan;
    double pmax = 0.0;
    for (const auto& q : points) pmax = std::max(pmax, q.pressure_Pa);
    // Bins from 0 up (tension windows, p < 0, are left out: the onset is sought on compression).
    const std::size_t nb = static_cast<std::size_t>(std::floor(pmax / bin_Pa)) + 1;
    std::vector<double> sum(nb, 0.0), cnt(nb, 0.0);
    for (const auto& q : points) {
        if (!(q.pressure_Pa >= 0.0) || !std::isfinite(q.lambda)) continue;
        const std::size_t k = std::min(nb - 1, static_cast<std::size_t>(q.pressure_Pa / bin_Pa));
        sum[k] += q.lambda;
        cnt[k] += 1.0;
    }
    for (std::size_t k = 0; k < nb; ++k) {
        c.pressure_Pa.push_back((static_cast<double>(k) + 0.5) * bin_Pa);
        c.lambda.push_back(cnt[k] > 0 ? sum[k] / cnt[k] : nan);
        c.count.push_back(cnt[k]);
        if (std::isnan(c.critical_pressure_Pa) && cnt[k] > 0 && sum[k] / cnt[k] > lambda_onset)
            c.critical_pressure_Pa = static_cast<double>(k) * bin_Pa;
    }
    return c;
}

} // namespace shockdem::analysis
