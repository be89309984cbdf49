// geometry.interface = "bonded" (docs/mechanics.md "Bonded interface"): welding the flyer-target interface changes
// nothing on a steady plateau. The alpha flyer (cases/flyer_alpha.toml, transition off) at 1000 m/s on short plates,
// contact against bonded: the same single wave, its plateau and speed.
#include "io/deck.hpp"
#include "run/runner.hpp"

#include <catch2/catch.hpp>

using namespace shockdem;

TEST_CASE("a bonded flyer-target interface leaves the shock's plateau and speed as the contact interface gives them",
          "[run][interface]") {
    const auto measure = [](const char* interface) {
        const io::Deck d = io::load_deck(std::string(SHOCKDEM_SOURCE_DIR) + "/cases/flyer_alpha.toml",
                                         {"geometry.impact_speed=1000 m/s", "geometry.flyer_length=600um",
                                          "geometry.target_length=900um", "run.end_time=0.12us",
                                          "run.snapshot_interval=10ns", std::string("geometry.interface=") + interface});
        return run::run_and_measure(d).shock;
    };
    const auto contact = measure("contact"), bonded = measure("bonded");
    REQUIRE(contact.refused.empty());
    REQUIRE(bonded.refused.empty());
    REQUIRE(contact.waves.size() == 1);
    REQUIRE(bonded.waves.size() == 1);
    const auto &c = contact.final_state, &b = bonded.final_state;
    // The plateau is set by the jump conditions (up = v/2 on both sides of a symmetric impact): the two agree to the
    // plateau's own scatter (the median of its bins, ~1e-5 relative here); the speed is a fit over 9 snapshots of a
    // front ~3 bins wide: 0.2 %. A contact that clapped, or a weld that pulled, would move up by far more.
    CHECK(b.up_m_s == Approx(c.up_m_s).epsilon(1e-4));
    CHECK(b.sigma_xx_Pa == Approx(c.sigma_xx_Pa).epsilon(1e-4));
    CHECK(b.v_over_v0 == Approx(c.v_over_v0).epsilon(1e-5));
    CHECK(b.us_m_s == Approx(c.us_m_s).epsilon(2e-3));
    CHECK(b.up_m_s == Approx(500.0).epsilon(5e-3));
}
