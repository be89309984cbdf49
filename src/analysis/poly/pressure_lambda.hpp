#pragma once
// Local average pressure vs transformed mass fraction (the study's Fig. 10): the specimen is cut into windows
// along the propagation direction (27 um wide, the full width in y: bin_along_x of profile.hpp gives each
// window's mean pressure and mass-weighted lambda); the points of all windows and snapshots form the p-lambda
// cloud. Its curve: the mean lambda in pressure bins. Critical pressure: the lower edge of the first pressure
// bin (ascending) whose mean lambda exceeds the onset level (the issue: 0.01), NaN if none does.
#include <cstddef>
#include <vector>

namespace shockdem::analysis {

struct PressureLambdaPoint {
    double time_s = 0.0, x_m = 0.0, pressure_Pa = 0.0, lambda = 0.0;
};

struct PressureLambdaCurve {
    std::vector<double> pressure_Pa;  // bin centres
    std::vector<double> lambda;       // mean lambda of the points in the bin (NaN: empty)
    std::vector<double> count;
    double critical_pressure_Pa = 0.0;
};

PressureLambdaCurve pressure_lambda_curve(const std::vector<PressureLambdaPoint>& points, double bin_Pa,
                                          double lambda_onset);

} // namespace shockdem::analysis
