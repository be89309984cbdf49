// The epsilon fraction lambda and the temperature in profiles and shock states (src/analysis/): mass-weighted
// bin means, NaN where not tracked, and the plateau values behind each wave of a two-wave profile.
#include "analysis/fronts.hpp"
#include "analysis/hugoniot.hpp"
#include "analysis/profile.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace shockdem::analysis;

namespace {

constexpr double kBin = 27e-6;

// Like test_fronts.cpp's synthetic profile, with lambda and T stepping at the same fronts as u:
// level k holds (u[k], lambda[k], T[k]); level 0 is the state ahead (right end).
struct Level {
    double u, lambda, T;
};

Profile two_field_profile(double t, const std::vector<Level>& lv, const std::vector<double>& xf, double L = 3000e-6,
                          double w = 8e-6) {
    std::vector<double> x, vx, m, s, rho, p, lam, T;
    const double rho0 = 7870.0;
    for (double xi = 4.5e-6; xi < L; xi += 7.794e-6)
        for (int row = 0; row < 3; ++row) {
            double u = lv[0].u, l = lv[0].lambda, th = lv[0].T;
            for (std::size_t k = 0; k < xf.size(); ++k) {
                const double step = 0.5 * (1.0 - std::tanh((xi - xf[k]) / w));
                u += (lv[k + 1].u - lv[k].u) * step;
                l += (lv[k + 1].lambda - lv[k].lambda) * step;
                th += (lv[k + 1].T - lv[k].T) * step;
            }
            x.push_back(xi);
            vx.push_back(u);
            // Unequal masses (1, 2, 3 per row) so a plain element mean would differ from the mass-weighted one
            // wherever lambda or T vary inside a bin; on plateaus they agree.
            m.push_back(1.0 + row);
            s.push_back(rho0 * 5000.0 * u);
            rho.push_back(rho0 / (1.0 - u / 5000.0));
            p.push_back(0.9 * rho0 * 5000.0 * u);
            lam.push_back(l);
            T.push_back(th);
        }
    return bin_along_x({x, vx, m, s, rho, p, lam, T}, kBin, t);
}

} // namespace

TEST_CASE("binning: lambda and T are mass-weighted bin means", "[analysis][profile]") {
    // Bin 0 holds masses 1 and 3 with lambda 0 and 1, T 300 and 700 K: the epsilon mass fraction of the bin is
    // 3/4 and the mass-weighted T (300 + 3*700)/4 = 600 K. The element mean would give 0.5 and 500 K.
    const std::vector<double> x = {1e-6, 2e-6, 30e-6, 90e-6}, vx = {0, 0, 0, 0}, m = {1, 3, 2, 5};
    const std::vector<double> s = {0, 0, 0, 0}, rho = {1, 1, 1, 1}, p = {0, 0, 0, 0};
    const std::vector<double> lam = {0.0, 1.0, 0.25, 0.5}, T = {300.0, 700.0, 310.0, 900.0};
    const Profile pr = bin_along_x({x, vx, m, s, rho, p, lam, T}, kBin, 0.0);
    REQUIRE(pr.size() == 4);
    REQUIRE(pr.lambda.size() == 4);
    REQUIRE(pr.temperature_K.size() == 4);
    // A handful of additions and one division: exact to a few ulp.
    CHECK(pr.lambda[0] == Approx(0.75).epsilon(1e-14));
    CHECK(pr.temperature_K[0] == Approx(600.0).epsilon(1e-14));
    CHECK(pr.lambda[1] == Approx(0.25).epsilon(1e-14));  // one element: its own values
    CHECK(pr.temperature_K[1] == Approx(310.0).epsilon(1e-14));
    CHECK(std::isnan(pr.lambda[2]));  // empty bin
    CHECK(std::isnan(pr.temperature_K[2]));
    CHECK(pr.lambda[3] == Approx(0.5).epsilon(1e-14));
    CHECK(pr.temperature_K[3] == Approx(900.0).epsilon(1e-14));
}

TEST_CASE("binning: lambda and T are NaN when not given, and must match the element count", "[analysis][profile]") {
    const std::vector<double> x = {1e-6, 30e-6}, one = {1, 1}, zero = {0, 0};
    const Profile pr = bin_along_x({x, zero, one, zero, one, zero, {}, {}}, kBin, 0.0);
    REQUIRE(pr.size() == 2);
    CHECK(std::isnan(pr.lambda[0]));
    CHECK(std::isnan(pr.temperature_K[1]));
    const std::vector<double> short_lambda = {0.0};
    CHECK_THROWS_AS(bin_along_x({x, zero, one, zero, one, zero, short_lambda, {}}, kBin, 0.0), std::invalid_argument);
}

TEST_CASE("two waves: plateau lambda and T behind the shock (P1) and the transformation wave (P2)",
          "[analysis][hugoniot]") {
    // Ahead alpha at 300 K; behind the P1 shock still alpha, heated to 340 K; behind the P2 transformation wave
    // 60 % epsilon at 480 K. The fronts move at 5200 and 4100 m/s.
    const std::vector<Level> lv = {{0.0, 0.0, 300.0}, {100.0, 0.0, 340.0}, {300.0, 0.6, 480.0}};
    const double us1 = 5200.0, us2 = 4100.0;
    std::vector<Profile> series;
    for (int k = 0; k <= 10; ++k) {
        const double t = 40e-9 * k;
        series.push_back(two_field_profile(t, lv, {200e-6 + us1 * t, 150e-6 + us2 * t}));
    }
    // The binned profile carries the levels on the plateaus (every bin of the leftmost part is level 2).
    const Profile& last = series.back();
    CHECK(last.lambda[3] == Approx(0.6).epsilon(1e-9));
    CHECK(last.temperature_K[3] == Approx(480.0).epsilon(1e-9));

    ShockOptions opt;
    opt.rho0_kg_m3 = 7870.0;
    opt.t_min_s = 50e-9;
    const ShockMeasurement m = measure_shock(series, opt);
    REQUIRE(m.waves.size() == 2);
    // Plateau bins lie >= 2 bins (54 um = 6.75 step half-widths) from a front, where the tanh step differs from
    // its limit by < 1e-5 of the jump; the plateau means are the levels to 1e-6 relative, as for u_p in
    // test_fronts.cpp.
    CHECK(m.waves[0].lambda == Approx(0.0).margin(1e-6));
    CHECK(m.waves[0].temperature_K == Approx(340.0).epsilon(1e-6));
    CHECK(m.waves[1].lambda == Approx(0.6).epsilon(1e-6));
    CHECK(m.waves[1].temperature_K == Approx(480.0).epsilon(1e-6));
    // The final state is the state behind the last wave.
    CHECK(m.final_state.lambda == Approx(0.6).epsilon(1e-6));
    CHECK(m.final_state.temperature_K == Approx(480.0).epsilon(1e-6));
}

TEST_CASE("plateaus without lambda / T give NaN, never a fake alpha state", "[analysis][fronts]") {
    std::vector<double> x, vx, one, zero;
    for (double xi = 4.5e-6; xi < 3000e-6; xi += 7.794e-6) {
        x.push_back(xi);
        vx.push_back(xi < 1000e-6 ? 200.0 : 0.0);
        one.push_back(1.0);
        zero.push_back(0.0);
    }
    const Profile pr = bin_along_x({x, vx, one, zero, one, zero, {}, {}}, kBin, 1e-7);
    const WaveProfile w = find_fronts(pr);
    REQUIRE(w.waves() == 1);
    CHECK(std::isnan(w.plateaus[1].lambda));
    CHECK(std::isnan(w.plateaus[1].temperature_K));
}
