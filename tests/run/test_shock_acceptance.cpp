// run::judge_shock on made-up measurements of the study's flyer plate (cases/flyer_plate.toml, transition on):
// each of its three tests refuses what it should and passes a consistent row.
#include "io/deck.hpp"
#include "run/shock_acceptance.hpp"

#include <catch2/catch.hpp>

using namespace shockdem;

namespace {

const io::Deck& flyer_deck(double speed) {
    static const io::Deck d1 = io::load_deck(std::string(SHOCKDEM_SOURCE_DIR) + "/cases/flyer_plate.toml",
                                             {"geometry.impact_speed=2000 m/s"});
    static const io::Deck d2 = io::load_deck(std::string(SHOCKDEM_SOURCE_DIR) + "/cases/flyer_plate.toml",
                                             {"geometry.impact_speed=3000 m/s"});
    return speed == 2000 ? d1 : d2;
}

// One steady wave from rest, consistent by construction: sigma = rho0 Us up, V/V0 = 1 - up/Us.
analysis::ShockMeasurement single_wave(double up, double us, double lambda) {
    analysis::WaveState w;
    w.up_m_s = up;
    w.us_m_s = us;
    w.sigma_xx_Pa = 7870.0 * us * up;
    w.v_over_v0 = 1.0 - up / us;
    w.lambda = lambda;
    analysis::ShockMeasurement m;
    m.waves = {w};
    m.final_state = w;
    m.snapshots_used = 10;
    return m;
}

}  // namespace

TEST_CASE("judge_shock passes a steady row the lattice holds", "[run][acceptance]") {
    // 2000 m/s: up = 1.0 km/s, Us 4.94 km/s (V/V0 0.798, inside the limit 0.7398).
    const auto v = run::judge_shock(flyer_deck(2000), single_wave(1000.0, 4940.0, 1.0));
    CHECK(v.refused.empty());
    CHECK(v.expected_up_m_s == 1000.0);
}

TEST_CASE("judge_shock refuses a final particle velocity off v/2 by more than 0.5 %", "[run][acceptance]") {
    const auto v = run::judge_shock(flyer_deck(2000), single_wave(994.0, 4940.0, 1.0));  // -0.6 %
    CHECK_THAT(v.refused, Catch::Contains("the impact gives 1 km/s (-0.60 %"));
    CHECK(run::judge_shock(flyer_deck(2000), single_wave(996.0, 4940.0, 1.0)).refused.empty());  // -0.4 %
}

TEST_CASE("judge_shock refuses a wave that misses its jump conditions by more than 2 %", "[run][acceptance]") {
    auto m = single_wave(1000.0, 4940.0, 1.0);
    m.waves[0].sigma_xx_Pa *= 1.03;  // momentum jump off by 3 %
    m.final_state = m.waves[0];
    CHECK_THAT(run::judge_shock(flyer_deck(2000), m).refused, Catch::Contains("wave 1 does not satisfy the jump conditions"));
    m.waves[0].sigma_xx_Pa /= 1.03 / 1.01;  // 1 %: accepted
    m.final_state = m.waves[0];
    CHECK(run::judge_shock(flyer_deck(2000), m).refused.empty());
}

TEST_CASE("judge_shock refuses a plateau beyond the lattice's stability limit, whatever else holds", "[run][acceptance]") {
    // 3000 m/s: a perfectly steady wave at up = 1.5 km/s, V/V0 = 0.7369 (the model's own eps Hugoniot).
    const auto v = run::judge_shock(flyer_deck(3000), single_wave(1500.0, 5700.9, 1.0));
    CHECK_THAT(v.refused, Catch::Contains("beyond the lattice's stability limit V/V0 = 0.739"));
    CHECK(v.stability_limit_v_over_v0 == Approx(0.7398).margin(2e-3));
}

TEST_CASE("hugoniot_order_violations names the neighbouring rows out of Hugoniot order", "[run][acceptance]") {
    // The issue-18 rows before the refusals: 3000 m/s at 63.2 GPa, 4000 m/s at 80.2 GPa but V/V0 0.780 > 0.7385.
    const std::vector<run::HugoniotPoint> rows = {{4000, 80.18e9, 0.780028}, {2900, 64.23e9, 0.742451}, {3000, 63.20e9, 0.738495}};
    const auto v = run::hugoniot_order_violations(rows);
    REQUIRE(v.size() == 2);
    CHECK_THAT(v[0], Catch::StartsWith("2900 and 3000 m/s (sigma_xx 64.23 -> 63.2 GPa"));
    CHECK_THAT(v[1], Catch::StartsWith("3000 and 4000 m/s"));
    CHECK(run::hugoniot_order_violations({{2800, 61.2e9, 0.748}, {2900, 64.2e9, 0.742}}).empty());
}
