// The polycrystal analysis on synthetic fields with known answers: the front line, its midline and
// irregularity; the grain-boundary statistics; the p-lambda curve's critical pressure; seed statistics.
#include "analysis/poly/boundary_statistics.hpp"
#include "analysis/poly/front_line.hpp"
#include "analysis/poly/pressure_lambda.hpp"
#include "analysis/poly/seed_spread.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace shockdem::analysis;

TEST_CASE("a sinusoidal front has midline a and irregularity b / sqrt2", "[analysis][poly]") {
    // Points on a fine grid; u = 1 behind x_f(y) = a + b sin(2 pi y / W), 0 ahead. Level 0.5.
    const double W = 360.0, a = 200.0, b = 30.0, pi = 3.14159265358979;
    std::vector<double> x, y, u;
    for (double yy = 0.25; yy < W; yy += 0.5)
        for (double xx = 0.25; xx < 400.0; xx += 0.5) {
            x.push_back(xx);
            y.push_back(yy);
            u.push_back(xx < a + b * std::sin(2 * pi * yy / W) ? 1.0 : 0.0);
        }
    const FrontLine f = front_line(x, y, u, W, 10.0, 1.0, 0.5);
    REQUIRE(f.bins_found == 36);
    // Each y bin averages the step over 10 units of y; the bin means sample a sine of 36 points per period, so the
    // midline is a to the x binning (~0.5) and the std is b/sqrt2 reduced by the bin averaging
    // sinc(pi 10/360) = 0.9987, to the x binning.
    CHECK(f.midline_m == Approx(a).margin(0.5));
    CHECK(f.irregularity_m == Approx(b / std::sqrt(2.0) * 0.9987).margin(0.5));
}

TEST_CASE("a flat front has zero irregularity and the interpolated crossing", "[analysis][poly]") {
    std::vector<double> x, y, u;
    for (double yy = 0.5; yy < 20.0; yy += 1.0)
        for (double xx = 0.5; xx < 50.0; xx += 1.0) {
            x.push_back(xx);
            y.push_back(yy);
            u.push_back(xx < 20.0 ? 700.0 : 0.0);
        }
    const FrontLine f = front_line(x, y, u, 20.0, 5.0, 1.0, 350.0);
    // Bins of width 1 centred at 19.5 (u = 700) and 20.5 (u = 0): the level 350 crosses at x = 20.
    CHECK(f.midline_m == Approx(20.0).epsilon(1e-12));
    CHECK(f.irregularity_m == Approx(0.0).margin(1e-12));
}

TEST_CASE("grain-boundary statistics count the shocked and transformed elements", "[analysis][poly]") {
    // 10 elements: x = 0..9; the first 6 shocked (x < 5.5); boundary flags on 0, 1, 7; transformed 0, 1, 2.
    std::vector<double> x, lam, dist;
    std::vector<std::uint8_t> gb;
    for (int i = 0; i < 10; ++i) {
        x.push_back(i);
        lam.push_back(i < 3 ? 1.0 : 0.0);
        gb.push_back(i == 0 || i == 1 || i == 7);
        dist.push_back(i);
    }
    const auto s = boundary_statistics(x, lam, gb, dist, {}, {5.5, 0.0, 0.0, 0.5});
    CHECK(s.transformed == 3);
    CHECK(s.boundary_share_all == Approx(0.3));
    CHECK(s.boundary_share_shocked == Approx(2.0 / 6.0));
    CHECK(s.boundary_share_transformed == Approx(2.0 / 3.0));
    CHECK(s.transformed_fraction_boundary == Approx(1.0));
    CHECK(s.transformed_fraction_interior == Approx(0.25));
    CHECK(s.mean_distance_transformed_m == Approx(1.0));
    CHECK(s.mean_distance_shocked_m == Approx(2.5));
    CHECK(s.band_boundary + s.band_interior == 0);  // no band given
}

TEST_CASE("grain-boundary statistics leave out uncounted elements and count the front band", "[analysis][poly]") {
    // Same 10 elements; elements 0 and 1 (boundary, transformed: the wall layer's interface) are not counted;
    // band [1.5, 7.5): elements 2..7, boundary 7 (untransformed), interior 2 (transformed) .. 6.
    std::vector<double> x, lam, dist;
    std::vector<std::uint8_t> gb, counted;
    for (int i = 0; i < 10; ++i) {
        x.push_back(i);
        lam.push_back(i < 3 ? 1.0 : 0.0);
        gb.push_back(i == 0 || i == 1 || i == 7);
        dist.push_back(i);
        counted.push_back(i >= 2);
    }
    const auto s = boundary_statistics(x, lam, gb, dist, counted, {5.5, 1.5, 7.5, 0.5});
    CHECK(s.transformed == 1);
    CHECK(s.boundary_share_all == Approx(1.0 / 8.0));
    CHECK(s.boundary_share_shocked == Approx(0.0));  // shocked and counted: 2..5, none boundary
    CHECK(s.boundary_share_transformed == Approx(0.0));
    CHECK(s.band_boundary == 1);
    CHECK(s.band_boundary_transformed == 0);
    CHECK(s.band_interior == 5);
    CHECK(s.band_interior_transformed == 1);
    FrontBandPooled pooled;
    pooled.add(s);
    CHECK(pooled.preference() == Approx(0.0));  // (0/1) / (1/5)
    // A second snapshot where the band's boundary element has transformed and no interior one: pooled 1/2 / 1/10.
    BoundaryStatistics t;
    t.band_boundary = 1;
    t.band_boundary_transformed = 1;
    t.band_interior = 5;
    pooled.add(t);
    CHECK(pooled.preference() == Approx((1.0 / 2.0) / (1.0 / 10.0)));
    CHECK(std::isnan(FrontBandPooled{}.preference()));
}

TEST_CASE("the critical pressure is the first bin whose mean lambda exceeds the onset", "[analysis][poly]") {
    std::vector<PressureLambdaPoint> pts;
    for (int k = 0; k < 40; ++k) {
        const double p = 0.5e9 * k + 0.1e9;  // one point per 0.5 GPa bin
        pts.push_back({0.0, 0.0, p, p < 8.0e9 ? 0.0 : 0.2});
    }
    const auto c = pressure_lambda_curve(pts, 0.5e9, 0.01);
    CHECK(c.critical_pressure_Pa == Approx(8.0e9));
    CHECK(c.pressure_Pa.size() == 40);
    std::vector<PressureLambdaPoint> none = {{0, 0, 5e9, 0.0}};
    CHECK(std::isnan(pressure_lambda_curve(none, 0.5e9, 0.01).critical_pressure_Pa));
}

TEST_CASE("seed statistics: sample spread, binned curves and slopes", "[analysis][poly]") {
    const auto m = mean_spread({1.0, 2.0, 3.0, std::nan("")});
    CHECK(m.n == 3);
    CHECK(m.mean == Approx(2.0));
    CHECK(m.spread == Approx(1.0));
    Curve a{{0.0, 1.0, 2.0, 3.0}, {0.0, 2.0, 4.0, 6.0}}, b{{0.0, 1.0, 2.0, 3.0}, {1.0, 3.0, 5.0, 7.0}};
    CHECK(slope(a) == Approx(2.0));
    const auto bc = bin_curves({a, b}, 0.0, 4.0, 2);
    REQUIRE(bc.x.size() == 2);
    CHECK(bc.y[0].mean == Approx(1.5));  // a: (0 + 2)/2 = 1, b: 2 -> 1.5
    CHECK(bc.y[0].spread == Approx(std::sqrt(0.5)));
    CHECK(bc.y[1].n == 2);
}

TEST_CASE("a curve's value where it first reaches a distance", "[analysis][poly]") {
    // Irregularity vs front midline: 10 um at 100 um, 30 um at 300 um, then the midline jitters back and on.
    const Curve c{{100.0, 300.0, 250.0, 500.0}, {10.0, 30.0, 20.0, 60.0}};
    CHECK(value_at_first_reach(c, 200.0) == Approx(20.0));  // first segment, halfway: exact linear interpolation
    CHECK(value_at_first_reach(c, 100.0) == 10.0);           // a point exactly at x
    // 275 um is first reached on 100 -> 300 (10 + 0.875 x 20), not on the way back (300 -> 250 would give 25).
    CHECK(value_at_first_reach(c, 275.0) == Approx(27.5));
    CHECK(value_at_first_reach(c, 400.0) == Approx(44.0));   // 250 -> 500: 20 + 0.6 x 40
    CHECK(std::isnan(value_at_first_reach(c, 600.0)));       // never reached
    CHECK(std::isnan(value_at_first_reach(c, 50.0)));        // before the first point: not reached from the start
    CHECK(std::isnan(value_at_first_reach(Curve{}, 1.0)));
}
