#pragma once
// Seed-to-seed statistics of the polycrystal study: each seed gives a curve y(x) (irregularity vs propagation
// distance, a fraction vs time); the curves are averaged on common x bins, with the spread (sample standard
// deviation over seeds) that a statement such as "grows with distance" or "coarse > fine" must beat.
#include <cstddef>
#include <vector>

namespace shockdem::analysis {

struct MeanSpread {
    double mean = 0.0, spread = 0.0;  // spread: sample standard deviation (0 for one value); NaN mean if none
    std::size_t n = 0;
};
MeanSpread mean_spread(const std::vector<double>& values);  // NaN values are skipped

struct Curve { std::vector<double> x, y; };
struct BinnedCurves {
    std::vector<double> x;                // bin centres
    std::vector<MeanSpread> y;            // over the curves with a point in the bin (each curve's bin mean)
};
// Bins [x_lo, x_hi) into `bins` equal bins; each curve contributes the mean of its points in a bin.
BinnedCurves bin_curves(const std::vector<Curve>& curves, double x_lo, double x_hi, std::size_t bins);

// Least-squares slope dy/dx of one curve (NaN with fewer than two points).
double slope(const Curve& c);

// y where the curve first reaches x (its points in order, e.g. irregularity vs front midline over time): linear
// interpolation on the first segment whose ends bracket x (a point at x exactly: its y); NaN if it never does.
double value_at_first_reach(const Curve& c, double x);

} // namespace shockdem::analysis
