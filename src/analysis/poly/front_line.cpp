#include "analysis/poly/front_line.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shockdem::analysis {

FrontLine front_line(std::span<const double> x, std::span<const double> y, std::span<const double> u_rel,
                     double width, double y_bin, double x_bin, double level) {
    FrontLine f;
    const std::size_t ny = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(width / y_bin + 1e-9)));
    const double dy = width / static_cast<double>(ny);
    double xmax = 0.0;
    for (double v : x) xmax = std::max(xmax, v);
    const std::size_t nx = static_cast<std::size_t>(std::floor(std::max(0.0, xmax) / x_bin)) + 1;
    std::vector<double> sum(nx * ny, 0.0), cnt(nx * ny, 0.0);
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (!(x[i] >= 0.0)) continue;
        const std::size_t ix = std::min(nx - 1, static_cast<std::size_t>(x[i] / x_bin));
        double yy = std::fmod(y[i], width);
        if (yy < 0) yy += width;
        const std::size_t iy = std::min(ny - 1, static_cast<std::size_t>(yy / dy));
        sum[iy * nx + ix] += u_rel[i];
        cnt[iy * nx + ix] += 1.0;
    }
    const double nan = std::numeric_limits<double>::quiet_NaN();
    double s = 0.0;
    for (std::size_t iy = 0; iy < ny; ++iy) {
        f.y_m.push_back((static_cast<double>(iy) + 0.5) * dy);
        double front = nan;
        // Rightmost occupied bin with u >= level, and the next occupied bin to its right (u < level).
        double u_right = nan, x_right = nan;
        for (std::size_t k = nx; k-- > 0;) {
            const double c = cnt[iy * nx + k];
            if (c == 0.0) continue;
            const double u = sum[iy * nx + k] / c, xc = (static_cast<double>(k) + 0.5) * x_bin;
            if (u >= level) {
                front = std::isnan(u_right) ? xc : xc + (x_right - xc) * (u - level) / (u - u_right);
                break;
            }
            u_right = u;
            x_right = xc;
        }
        f.x_m.push_back(front);
        if (!std::isnan(front)) {
            s += front;
            ++f.bins_found;
        }
    }
    if (f.bins_found == 0) {
        f.midline_m = f.irregularity_m = nan;
        return f;
    }
    f.midline_m = s / static_cast<double>(f.bins_found);
    double v = 0.0;
    for (double xf : f.x_m)
        if (!std::isnan(xf)) v += (xf - f.midline_m) * (xf - f.midline_m);
    f.irregularity_m = std::sqrt(v / static_cast<double>(f.bins_found));
    return f;
}

} // namespace shockdem::analysis
