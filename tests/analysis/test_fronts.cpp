// Shock analysis on synthetic profiles with known answers (src/analysis/): binning, plateaus and fronts
// (one and two waves), wave speeds by a linear fit, and the Rayleigh-line state on a static curve.
#include "analysis/fronts.hpp"
#include "analysis/hugoniot.hpp"
#include "analysis/profile.hpp"

#include <catch2/catch.hpp>
#include <cmath>

using namespace shockdem::analysis;

namespace {

constexpr double kBin = 27e-6;

// A body [0, L) at time t with a smooth step (tanh, half-width w) per wave: levels[0] ahead (right end),
// levels[k] behind front k at xf[k-1]. Elements every 9 um / 3 rows; the profile is binned like a run's.
Profile synthetic(double t, const std::vector<double>& levels, const std::vector<double>& xf, double L = 3000e-6,
                  double w = 8e-6, double rho0 = 7870.0) {
    std::vector<double> x, vx, m, s, rho, p;
    for (double xi = 4.5e-6; xi < L; xi += 7.794e-6)
        for (int row = 0; row < 3; ++row) {
            double u = levels[0];
            for (std::size_t k = 0; k < xf.size(); ++k)
                u += (levels[k + 1] - levels[k]) * 0.5 * (1.0 - std::tanh((xi - xf[k]) / w));
            x.push_back(xi);
            vx.push_back(u);
            m.push_back(1.0);
            // An elastic-looking state: sigma = rho0 * 5000 * u, density rho0 / (1 - u/5000).
            s.push_back(rho0 * 5000.0 * u);
            rho.push_back(rho0 / (1.0 - u / 5000.0));
            p.push_back(0.9 * rho0 * 5000.0 * u);
        }
    return bin_along_x({x, vx, m, s, rho, p, {}, {}}, kBin, t);
}

} // namespace

TEST_CASE("binning: fixed bins aligned to x = 0, mass-weighted velocity, empty bins NaN", "[analysis][profile]") {
    const std::vector<double> x = {1e-6, 2e-6, 30e-6, 90e-6}, vx = {1, 3, 5, 7}, m = {1, 3, 1, 1};
    const std::vector<double> s = {2, 4, 6, 8}, rho = {1, 1, 1, 1}, p = {0, 0, 0, 0};
    const Profile pr = bin_along_x({x, vx, m, s, rho, p, {}, {}}, kBin, 0.0);
    REQUIRE(pr.size() == 4);
    CHECK(pr.x_m[0] == Approx(13.5e-6));
    CHECK(pr.up_m_s[0] == Approx((1 * 1 + 3 * 3) / 4.0));  // mass weighted
    CHECK(pr.sigma_xx_Pa[0] == Approx(3.0));               // element mean
    CHECK(pr.count[2] == 0);
    CHECK(std::isnan(pr.up_m_s[2]));
    CHECK(pr.up_m_s[3] == 7);
}

TEST_CASE("one wave: the front is where u crosses half the plateau", "[analysis][fronts]") {
    for (double xf : {700e-6, 1013e-6, 1950e-6}) {
        const WaveProfile w = find_fronts(synthetic(1e-7, {0.0, 250.0}, {xf}));
        REQUIRE(w.waves() == 1);
        CHECK(w.plateaus[0].up_m_s == Approx(0.0).margin(1e-6));
        CHECK(w.plateaus[1].up_m_s == Approx(250.0).epsilon(1e-6));
        CHECK(w.fronts[0].level_m_s == Approx(125.0).epsilon(1e-6));
        // Binning smears the step over a bin; a symmetric step is still located to a small fraction of a bin.
        CHECK(w.fronts[0].x_m == Approx(xf).margin(0.1 * kBin));
    }
}

TEST_CASE("two waves: one front per plateau step", "[analysis][fronts]") {
    const WaveProfile w = find_fronts(synthetic(1e-7, {0.0, 100.0, 300.0}, {2000e-6, 1200e-6}));
    REQUIRE(w.waves() == 2);
    CHECK(w.plateaus[1].up_m_s == Approx(100.0).epsilon(1e-6));
    CHECK(w.plateaus[2].up_m_s == Approx(300.0).epsilon(1e-6));
    CHECK(w.fronts[0].x_m == Approx(2000e-6).margin(0.1 * kBin));
    CHECK(w.fronts[1].x_m == Approx(1200e-6).margin(0.1 * kBin));
    CHECK(w.fronts[1].level_m_s == Approx(200.0).epsilon(1e-6));
}

TEST_CASE("no wave in an undisturbed body, no ahead state once the wave has left", "[analysis][fronts]") {
    CHECK(find_fronts(synthetic(0.0, {0.0}, {})).waves() == 0);
    const WaveProfile gone = find_fronts(synthetic(1e-7, {0.0, 250.0}, {2990e-6}));
    CHECK(gone.waves() == 0);
}

TEST_CASE("wave speeds by a linear fit over snapshots, plateau states", "[analysis][hugoniot]") {
    const double us1 = 5200.0, us2 = 4100.0, rho0 = 7870.0;
    std::vector<Profile> series;
    for (int k = 0; k <= 10; ++k) {
        const double t = 40e-9 * k;
        series.push_back(synthetic(t, {0.0, 100.0, 300.0}, {200e-6 + us1 * t, 150e-6 + us2 * t}));
    }
    ShockOptions opt;
    opt.rho0_kg_m3 = rho0;
    opt.t_min_s = 50e-9;
    const ShockMeasurement m = measure_shock(series, opt);
    REQUIRE(m.waves.size() == 2);
    // Front errors are a small fraction of a bin and not systematic in time: speeds to 0.5 %.
    CHECK(m.waves[0].us_m_s == Approx(us1).epsilon(5e-3));
    CHECK(m.waves[1].us_m_s == Approx(us2).epsilon(5e-3));
    CHECK(m.waves[0].up_m_s == Approx(100.0).epsilon(1e-6));
    CHECK(m.waves[1].up_m_s == Approx(300.0).epsilon(1e-6));
    CHECK(m.waves[1].sigma_xx_Pa == Approx(rho0 * 5000.0 * 300.0).epsilon(1e-6));
    CHECK(m.waves[1].v_over_v0 == Approx(1.0 - 300.0 / 5000.0).epsilon(1e-6));
    // Several waves: the final state's speed is the Rayleigh-line speed sigma / (rho0 up).
    CHECK(m.final_state.us_m_s == Approx(5000.0).epsilon(1e-6));
}

TEST_CASE("snapshots after the wave reaches the body's far face are left out, not read as a new wave", "[analysis][hugoniot]") {
    // One wave (Us 5200 m/s, up 100 m/s) in a 3000 um body; from t = 0.48 us on (front past 2500 um) the far face
    // region moves off at 2 up (a free face) and the rest ahead of the wave is gone: those snapshots are counted as
    // left out and the row is the wave's, from the snapshots before.
    const double us = 5200.0;
    std::vector<Profile> series;
    int past = 0;
    for (int k = 0; k <= 16; ++k) {
        const double t = 40e-9 * k, xf = 100e-6 + us * t;
        if (xf < 2500e-6) {
            series.push_back(synthetic(t, {0.0, 100.0}, {xf}));
        } else {
            series.push_back(synthetic(t, {200.0, 100.0}, {2600e-6}));  // released far face ahead of the plateau
            ++past;
        }
    }
    REQUIRE(past >= 3);
    ShockOptions opt;
    opt.rho0_kg_m3 = 7870.0;
    opt.t_min_s = 50e-9;
    const ShockMeasurement m = measure_shock(series, opt);
    REQUIRE(m.waves.size() == 1);
    CHECK(m.snapshots_past_far_face == past);
    CHECK(m.waves[0].us_m_s == Approx(us).epsilon(5e-3));
    CHECK(m.final_state.up_m_s == Approx(100.0).epsilon(1e-6));
    CHECK(m.note.empty());
}

TEST_CASE("wave speed is measured relative to moving undisturbed material (wall impact)", "[analysis][hugoniot]") {
    // A block moving at -500 m/s stopped by a wall: the material behind the front is at rest, the front moves
    // right at 4700 m/s in the lab, i.e. 5200 m/s into the material ahead.
    std::vector<Profile> series;
    for (int k = 1; k <= 8; ++k) {
        const double t = 50e-9 * k;
        series.push_back(synthetic(t, {-500.0, 0.0}, {100e-6 + 4700.0 * t}));
    }
    ShockOptions opt;
    opt.rho0_kg_m3 = 7870.0;
    const ShockMeasurement m = measure_shock(series, opt);
    REQUIRE(m.waves.size() == 1);
    CHECK(m.waves[0].fit.speed == Approx(4700.0).epsilon(5e-3));
    CHECK(m.waves[0].us_m_s == Approx(5200.0).epsilon(5e-3));
    CHECK(m.waves[0].up_m_s == Approx(500.0).epsilon(1e-6));
}

TEST_CASE("Rayleigh state on a static curve", "[analysis][hugoniot]") {
    // Linear curve sigma = M (1 - a): the shock speed is sqrt(M / rho0) at any amplitude, 1 - a = up / Us.
    const double M = 166e9, rho0 = 7870.0;
    const auto r = shock_state_on_curve([&](double a) { return M * (1.0 - a); }, rho0, 300.0);
    CHECK(r.us_m_s == Approx(std::sqrt(M / rho0)).epsilon(1e-9));
    CHECK(r.v_over_v0 == Approx(1.0 - 300.0 / std::sqrt(M / rho0)).epsilon(1e-9));
    CHECK(r.sigma_Pa == Approx(rho0 * r.us_m_s * 300.0).epsilon(1e-9));
}

TEST_CASE("a weak precursor ahead of the main wave is a wave, not part of the undisturbed state", "[analysis][fronts]") {
    // An elastic precursor of 7 % of the jump (35 of 500 m/s) at 2400 um ahead of P1 at 1500 um and P2 at 800 um.
    // Before issue 18 any run within 15 % of the range merged into the plateau ahead of it, the undisturbed one
    // included, which moved the reference state and put every up ~3 % low; ahead of the first front only the
    // flatness tolerance (6 %) merges now.
    const WaveProfile w = find_fronts(synthetic(1e-7, {0.0, 35.0, 330.0, 500.0}, {2400e-6, 1500e-6, 800e-6}));
    REQUIRE(w.waves() == 3);
    CHECK(w.plateaus[0].up_m_s == Approx(0.0).margin(1e-6));
    CHECK(w.plateaus[1].up_m_s == Approx(35.0).epsilon(1e-6));
    CHECK(w.plateaus[3].up_m_s == Approx(500.0).epsilon(1e-6));
    CHECK(w.fronts[0].x_m == Approx(2400e-6).margin(0.1 * kBin));
    // Ringing behind a front (a level within 15 % of the range of the plateau ahead) still merges.
    const WaveProfile r = find_fronts(synthetic(1e-7, {0.0, 500.0, 470.0}, {1500e-6, 800e-6}));
    CHECK(r.waves() == 1);
}
