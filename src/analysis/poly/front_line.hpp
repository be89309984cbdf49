#pragma once
// The shock-front line of a 2D specimen (the study's Fig. 6-8): for each bin in y, the x where the particle
// velocity relative to the initial motion reaches `level` (the study: 0.5 x impact speed), scanning from the
// undisturbed (+x) side; its midline x_m with equal areas of front on both sides (for equal y bins: the mean
// of the front positions) and the irregularity, the standard deviation of the front about x_m.
// Pure arrays in, numbers out (no particles, no files).
#include <cstddef>
#include <span>
#include <vector>

namespace shockdem::analysis {

struct FrontLine {
    std::vector<double> y_m;      // y bin centres
    std::vector<double> x_m;      // front position per y bin (NaN: no crossing in that bin)
    double midline_m = 0.0;       // x_m: mean over the bins with a crossing
    double irregularity_m = 0.0;  // standard deviation about the midline
    std::size_t bins_found = 0;
};

// u_rel: particle x velocity minus the initial (body) velocity, signed so that shocked material has u_rel > 0
// moving the front toward +x. Elements are binned in y bins of y_bin over [0, width) and, in each, x bins of
// x_bin from x = 0; the front is the rightmost x-bin pair (u >= level | u < level), linearly interpolated.
FrontLine front_line(std::span<const double> x, std::span<const double> y, std::span<const double> u_rel,
                     double width, double y_bin, double x_bin, double level);

} // namespace shockdem::analysis
