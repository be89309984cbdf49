#include "analysis/poly/seed_spread.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shockdem::analysis {

MeanSpread mean_spread(const std::vector<double>& values) {
    MeanSpread m;
    double s = 0.0;
    for (double v : values)
        if (std::isfinite(v)) {
            s += v;
            ++m.n;
        }
    if (m.n == 0) {
        m.mean = m.spread = std::numeric_limits<double>::quiet_NaN();
        return m;
    }
    m.mean = s / static_cast<double>(m.n);
    double q = 0.0;
    for (double v : values)
        if (std::isfinite(v)) q += (v - m.mean) * (v - m.mean);
    m.spread = m.n > 1 ? std::sqrt(q / static_cast<double>(m.n - 1)) : 0.0;
    return m;
}

BinnedCurves bin_curves(const std::vector<Curve>& curves, double x_lo, double x_hi, std::size_t bins) {
    BinnedCurves b;
    const double w = (x_hi - x_lo) / static_cast<double>(bins);
    std::vector<std::vector<double>> per_bin(bins);
    for (const Curve& c : curves) {
        std::vector<double> s(bins, 0.0), n(bins, 0.0);
        for (std::size_t k = 0; k < c.x.size(); ++k) {
            if (!std::isfinite(c.x[k]) || !std::isfinite(c.y[k]) || c.x[k] < x_lo || c.x[k] >= x_hi) continue;
            const std::size_t i = std::min(bins - 1, static_cast<std::size_t>((c.x[k] - x_lo) / w));
            s[i] += c.y[k];
            n[i] += 1.0;
        }
        for (std::size_t i = 0; i < bins; ++i)
            if (n[i] > 0) per_bin[i].push_back(s[i] / n[i]);
    }
    for (std::size_t i = 0; i < bins; ++i) {
        b.x.push_back(x_lo + (static_cast<double>(i) + 0.5) * w);
        b.y.push_back(mean_spread(per_bin[i]));
    }
    return b;
}

double slope(const Curve& c) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0, n = 0;
    for (std::size_t k = 0; k < c.x.size(); ++k) {
        if (!std::isfinite(c.x[k]) || !std::isfinite(c.y[k])) continue;
        sx += c.x[k];
        sy += c.y[k];
        sxx += c.x[k] * c.x[k];
        sxy += c.x[k] * c.y[k];
        n += 1;
    }
    const double den = n * sxx - sx * sx;
    if (n < 2 || !(std::abs(den) > 0)) return std::numeric_limits<double>::quiet_NaN();
    return (n * sxy - sx * sy) / den;
}

double value_at_first_reach(const Curve& c, double x) {
    const std::size_t n = std::min(c.x.size(), c.y.size());
    for (std::size_t k = 0; k < n; ++k) {
        if (!std::isfinite(c.x[k]) || !std::isfinite(c.y[k])) continue;
        if (c.x[k] == x) return c.y[k];
        if (k + 1 < n && std::isfinite(c.x[k + 1]) && std::isfinite(c.y[k + 1]) &&
            (c.x[k] - x) * (c.x[k + 1] - x) < 0.0) {
            const double t = (x - c.x[k]) / (c.x[k + 1] - c.x[k]);
            return c.y[k] + t * (c.y[k + 1] - c.y[k]);
        }
    }
    return std::numeric_limits<double>::quiet_NaN();
}

} // namespace shockdem::analysis
