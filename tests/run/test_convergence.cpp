// run::convergence_study building blocks: the observed-order arithmetic and the resolution -> deck mapping.
#include "core/units.hpp"
#include "io/deck.hpp"
#include "run/convergence.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace shockdem;

namespace {
const std::string kSource = SHOCKDEM_SOURCE_DIR;
}

TEST_CASE("observed order of synthetic sequences with known order", "[convergence]") {
    // q(h) = q* + C h^p exactly: the three-point formula returns p up to round-off (relative 1e-12 is ~1e4 ulps of
    // the log ratio, far above what three subtractions of O(1) numbers lose).
    const double qstar = 4.87, C = 0.3;
    for (double p : {1.0, 2.0}) {
        for (double r : {2.0, 3.0}) {
            const double h1 = 0.2, h2 = h1 / r, h3 = h2 / r;
            auto q = [&](double h) { return qstar + C * std::pow(h, p); };
            CHECK(run::observed_order(q(h1), q(h2), q(h3), r) == Approx(p).epsilon(1e-9));
        }
    }
    // Decreasing or increasing: the sign of C does not matter.
    CHECK(run::observed_order(1.0 - 0.04, 1.0 - 0.01, 1.0 - 0.0025, 2.0) == Approx(2.0).epsilon(1e-9));
    CHECK(run::observed_order(1.0 + 0.4, 1.0 + 0.2, 1.0 + 0.1, 2.0) == Approx(1.0).epsilon(1e-9));
    // Undefined: a zero difference, a non-finite value, no refinement.
    CHECK(std::isnan(run::observed_order(1.0, 1.0, 1.0, 2.0)));
    CHECK(std::isnan(run::observed_order(1.0, 2.0, NAN, 2.0)));
    CHECK(std::isnan(run::observed_order(1.0, 2.0, 2.5, 1.0)));
}

TEST_CASE("sweep differences and orders", "[convergence]") {
    run::Sweep s;
    s.h = {0.2, 0.1, 0.05};
    // quantity 0 second order, quantity 1 first order
    for (double h : s.h) s.values.push_back({5.0 + 2.0 * h * h, 1.0 - 0.5 * h});
    run::compute_sweep_orders(s);
    REQUIRE(s.diffs.size() == 2);
    REQUIRE(s.orders.size() == 1);
    CHECK(s.pair_ratio[0] == Approx(2.0));
    CHECK(s.triple_ratio[0] == Approx(2.0));
    CHECK(s.diffs[0][0] == Approx(2.0 * (0.01 - 0.04)));
    CHECK(s.diffs[1][1] == Approx(0.5 * 0.05));
    CHECK(s.orders[0][0] == Approx(2.0).epsilon(1e-9));
    CHECK(s.orders[0][1] == Approx(1.0).epsilon(1e-9));
    // Two different ratios: no three-point order.
    s.h = {0.2, 0.1, 0.025};
    run::compute_sweep_orders(s);
    CHECK(std::isnan(s.triple_ratio[0]));
    CHECK(std::isnan(s.orders[0][0]));
}

TEST_CASE("resolution to deck mapping keeps the rows, scales the bin and sets tau", "[convergence]") {
    const std::string file = kSource + "/cases/flyer_plate.toml";
    const io::Deck base = io::load_deck(file);
    REQUIRE(base.geometry.element_diameter_m == Approx(9 * units::um));
    REQUIRE(run::deck_tau_rule(base) == run::TauRule::Scaled);
    const double vm = base.material.data.material.transformation_speed_m_s;
    for (double d_um : {18.0, 9.0, 4.5}) {
        const double d = d_um * units::um;
        for (auto rule : {run::TauRule::Scaled, run::TauRule::Fixed}) {
            INFO("d = " << d_um << " um, tau " << run::tau_rule_name(rule));
            const io::Deck deck = io::load_deck(file, run::resolution_overrides(base, {0.05, d, rule}));
            // Exact decimal scalings of the deck's values: relative 1e-12 is round-off of one product.
            CHECK(deck.run.courant == Approx(0.05).epsilon(1e-12));
            CHECK(deck.geometry.element_diameter_m == Approx(d).epsilon(1e-12));
            CHECK(deck.geometry.thickness_m == Approx(d).epsilon(1e-12));
            CHECK(deck.geometry.width_m == Approx(3 * d).epsilon(1e-12));  // the deck's 3 rows across the period
            CHECK(deck.run.profile_bin_m == Approx(3 * d).epsilon(1e-12));  // 27 um = 3 d at the deck's d
            CHECK(deck.geometry.flyer_length_m == Approx(base.geometry.flyer_length_m));
            CHECK(deck.geometry.impact_speed_m_s == Approx(base.geometry.impact_speed_m_s));
            const double tau = run::deck_tau_s(deck);
            if (rule == run::TauRule::Scaled) CHECK(tau == Approx(d / vm).epsilon(1e-12));  // 18, 9, 4.5 ns
            else CHECK(tau == Approx(9 * units::ns).epsilon(1e-12));                         // 9 ns whatever d
        }
    }
    // Transition off: no tau rule but None applies.
    const io::Deck alpha = io::load_deck(kSource + "/cases/flyer_alpha.toml");
    CHECK(run::deck_tau_rule(alpha) == run::TauRule::None);
    CHECK(std::isnan(run::deck_tau_s(alpha)));
    CHECK_THROWS(run::resolution_overrides(alpha, {0.1, 9 * units::um, run::TauRule::Fixed}));
    CHECK_NOTHROW(io::load_deck(kSource + "/cases/flyer_alpha.toml",
                                run::resolution_overrides(alpha, {0.1, 4.5 * units::um, run::TauRule::None})));
}
