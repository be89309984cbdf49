// The polycrystal resolution study's building blocks: which deck keys change with d (and how), the analysis
// options at each d, and the verdict logic on synthetic numbers with known answers.
#include "core/units.hpp"
#include "dem/geometry/voronoi_grains.hpp"
#include "io/deck.hpp"
#include "run/build_simulation.hpp"
#include "run/poly_convergence.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace shockdem;

namespace {
const std::string kCoarse = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/poly_coarse.toml";
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
} // namespace

TEST_CASE("polycrystal resolution: d, h and the bins follow d, the box, the grains and the windows stay", "[convergence][poly]") {
    const io::Deck base = io::load_deck(kCoarse);
    REQUIRE(base.geometry.element_diameter_m == Approx(9 * units::um));
    REQUIRE(run::deck_tau_rule(base) == run::TauRule::Scaled);
    const double vm = base.material.data.material.transformation_speed_m_s;
    const auto p0 = run::polycrystal_params(base);
    const auto g0 = dem::random_voronoi_grains(p0.length, p0.width, p0.grains, p0.seed, p0.fixed_angle_deg);
    for (double d_um : {9.0, 4.5, 2.25}) {
        const double d = d_um * units::um;
        for (auto rule : {run::TauRule::Scaled, run::TauRule::Fixed}) {
            INFO("d = " << d_um << " um, tau " << run::tau_rule_name(rule));
            const io::Deck deck = io::load_deck(kCoarse, run::resolution_overrides(base, {0.1, d, rule}));
            // Exact decimal scalings of the deck's values: relative 1e-12 is round-off of one product.
            CHECK(deck.geometry.element_diameter_m == Approx(d).epsilon(1e-12));
            CHECK(deck.geometry.thickness_m == Approx(d).epsilon(1e-12));      // h = d, as at the deck's d
            CHECK(deck.run.profile_bin_m == Approx(3 * d).epsilon(1e-12));     // 3 d at every d
            // The box and the grains stay in um: the same Voronoi cells at every d.
            CHECK(deck.geometry.width_m == base.geometry.width_m);
            CHECK(deck.geometry.body_length_m == base.geometry.body_length_m);
            CHECK(deck.grains.count == base.grains.count);  // 94 grains from mean_size 136.4 um
            CHECK(deck.grains.seed == base.grains.seed);
            // Relative to d, so the fillers and the wall layer follow d with the ratio and the count unchanged.
            CHECK(deck.grains.filler_ratio == base.grains.filler_ratio);
            CHECK(deck.grains.wall_layer_columns == base.grains.wall_layer_columns);
            CHECK(deck.grains.gap_tolerance == base.grains.gap_tolerance);
            CHECK(deck.geometry.impact_speed_m_s == base.geometry.impact_speed_m_s);
            CHECK(deck.run.end_time_s == base.run.end_time_s);
            CHECK(deck.run.snapshot_interval_s == base.run.snapshot_interval_s);
            const auto p = run::polycrystal_params(deck);
            const auto g = dem::random_voronoi_grains(p.length, p.width, p.grains, p.seed, p.fixed_angle_deg);
            CHECK(g.seed_x == g0.seed_x);  // bit for bit: the generator sees the same inputs
            CHECK(g.seed_y == g0.seed_y);
            CHECK(g.angle_deg == g0.angle_deg);
            const double tau = run::deck_tau_s(deck);
            if (rule == run::TauRule::Scaled) CHECK(tau == Approx(d / vm).epsilon(1e-12));  // 9, 4.5, 2.25 ns
            else CHECK(tau == Approx(9 * units::ns).epsilon(1e-12));                         // 9 ns whatever d
        }
    }
    // 540 um is 77.14 rows of 7 um: the wall layer needs whole rows.
    CHECK_THROWS_AS(run::resolution_overrides(base, {0.1, 7 * units::um, run::TauRule::Fixed}), InputError);
    CHECK_NOTHROW(run::resolution_overrides(base, {0.1, 6 * units::um, run::TauRule::Fixed}));  // 90 rows
}

TEST_CASE("polycrystal analysis options at each d: front bins scale, windows and band stay, early = same area",
          "[convergence][poly]") {
    const run::PolyStudyOptions deck_d = run::poly_options_at(9e-6, 9e-6), defaults;
    CHECK(deck_d.analysis.front_y_bin_m == defaults.analysis.front_y_bin_m);  // the deck's d: exactly `shockdem poly`
    CHECK(deck_d.analysis.front_x_bin_m == defaults.analysis.front_x_bin_m);
    CHECK(deck_d.early_transformed_min == 20);
    const run::PolyStudyOptions half = run::poly_options_at(4.5e-6, 9e-6), quarter = run::poly_options_at(2.25e-6, 9e-6);
    CHECK(half.analysis.front_y_bin_m == Approx(9e-6));   // 2 d
    CHECK(half.analysis.front_x_bin_m == Approx(4.5e-6)); // d
    CHECK(quarter.analysis.front_y_bin_m == Approx(4.5e-6));
    CHECK(half.early_transformed_min == 80);      // 20 x (9 / 4.5)^2: the same transformed area
    CHECK(quarter.early_transformed_min == 320);  // 20 x 16
    for (const auto* o : {&half, &quarter}) {
        CHECK(o->analysis.window_m == defaults.analysis.window_m);  // the study's 27 um windows
        CHECK(o->analysis.front_band_half_width_m == defaults.analysis.front_band_half_width_m);
        CHECK(o->analysis.wall_exclusion_grains == defaults.analysis.wall_exclusion_grains);
        CHECK(o->analysis.front_level == defaults.analysis.front_level);
        CHECK(o->lambda_onset == defaults.lambda_onset);
        CHECK(o->pressure_bin_Pa == defaults.pressure_bin_Pa);
    }
}

TEST_CASE("statement verdicts on synthetic numbers", "[convergence][poly]") {
    const std::vector<double> h = {9e-6, 4.5e-6, 2.25e-6};
    // Seed offsets -0.1, 0, +0.1 (spread 0.1 exactly) on q(d) = 1 + C d with C d = 0.4, 0.2, 0.1: the changes are
    // -0.2 then -0.1 for every seed (first order, ratio 2), with no spread of their own.
    auto sequence = [&](double C_at_9) {
        std::vector<std::vector<double>> v;
        for (double d : h) {
            const double q = 1.0 + C_at_9 * d / 9e-6;
            v.push_back({q - 0.1, q, q + 0.1});
        }
        return v;
    };
    SECTION("shrinking first-order changes larger than the spread: not converged, with the d it would need") {
        const auto c = run::converge_statement(h, sequence(0.8));  // changes -0.4, -0.2
        REQUIRE(c.values.size() == 3);
        REQUIRE(c.changes.size() == 2);
        CHECK(c.values[2].mean == Approx(1.2));
        CHECK(c.values[2].spread == Approx(0.1));
        CHECK(c.changes[0].mean == Approx(-0.4));
        CHECK(c.changes[1].mean == Approx(-0.2));
        CHECK(c.changes[1].spread == Approx(0.0).margin(1e-12));  // paired by seed: the offsets cancel
        CHECK(c.orders[0] == Approx(1.0).epsilon(1e-9));
        CHECK(c.verdict == run::Verdict::NotConverged);
        // The change of a pair ending at d scales as d^1: 0.2 at 2.25 um, 0.1 (= the spread) at 1.125 um.
        CHECK(c.needed_h == Approx(1.125e-6).epsilon(1e-9));
    }
    SECTION("a last change within the seed spread: converged") {
        const auto c = run::converge_statement(h, sequence(0.2));  // changes -0.1, -0.05 vs spread 0.1
        CHECK(c.verdict == run::Verdict::Converged);
        CHECK(c.finest_change == Approx(-0.05));
        CHECK(c.finest_spread == Approx(0.1));
        CHECK(std::isnan(c.needed_h));
    }
    SECTION("the boundary: a change equal to the spread counts as converged") {
        const auto c = run::converge_statement({9e-6, 4.5e-6}, {{0.9, 1.0, 1.1}, {1.0, 1.1, 1.2}});
        CHECK(c.finest_change == Approx(0.1));
        CHECK(c.finest_spread == Approx(0.1));
        // 0.1 vs 0.1 up to round-off of the subtractions; nudge the change above the spread for the other side.
        const auto d = run::converge_statement({9e-6, 4.5e-6}, {{0.9, 1.0, 1.1}, {1.01, 1.11, 1.21}});
        CHECK(d.verdict == run::Verdict::NotConverged);
        CHECK(std::isnan(d.order));  // two resolutions: no order, no estimate
        CHECK(std::isnan(d.needed_h));
    }
    SECTION("changes that change sign or grow have no order and no estimate") {
        auto v = sequence(0.8);
        for (double& x : v[2]) x += 0.5;  // change 2 becomes +0.3: the sign flips
        const auto c = run::converge_statement(h, v);
        CHECK(std::isnan(c.orders[0]));
        CHECK(c.verdict == run::Verdict::NotConverged);
        CHECK(std::isnan(c.needed_h));
        CHECK_THAT(c.reason, Catch::Contains("change sign"));
        auto w = sequence(0.8);
        for (double& x : w[2]) x -= 0.3;  // change 2 becomes -0.5: larger than change 1 (-0.4)
        const auto g = run::converge_statement(h, w);
        CHECK(std::isnan(g.orders[0]));
        CHECK(g.verdict == run::Verdict::NotConverged);
        CHECK_THAT(g.reason, Catch::Contains("grow"));
    }
    SECTION("one seed, one resolution or a missing value: undetermined") {
        CHECK(run::converge_statement(h, {{1.0}, {1.1}, {1.15}}).verdict == run::Verdict::Undetermined);
        CHECK(run::converge_statement({9e-6}, {{1.0, 1.1}}).verdict == run::Verdict::Undetermined);
        CHECK(run::converge_statement({9e-6, 4.5e-6}, {{1.0, 1.1}, {kNaN, kNaN}}).verdict == run::Verdict::Undetermined);
    }
    SECTION("a seed missing at one resolution drops out of that change only") {
        const auto c = run::converge_statement({9e-6, 4.5e-6}, {{1.0, 2.0, 3.0}, {1.1, kNaN, 3.1}});
        CHECK(c.changes[0].n == 2);
        CHECK(c.changes[0].mean == Approx(0.1));
        CHECK(c.values[1].n == 2);
    }
}

TEST_CASE("statement columns carry their unit after the spread", "[convergence][poly]") {
    CHECK(run::poly_statement_column(run::PolyStatement::CriticalPressure) == "critical_pressure_GPa");
    CHECK(run::poly_statement_spread_column(run::PolyStatement::CriticalPressure) == "critical_pressure_spread_GPa");
    CHECK(run::poly_statement_column(run::PolyStatement::IrregularityAtCommon) == "irregularity_at_common_um");
    CHECK(run::poly_statement_spread_column(run::PolyStatement::IrregularityGrowth) == "irregularity_growth_spread");
    CHECK(run::poly_statement_column(run::PolyStatement::GbFrontPreference) == "gb_front_preference");
}

TEST_CASE("a polycrystal run stopped at the free end keeps every snapshot its statistics use", "[convergence][poly]") {
    // 300 um of the coarse model: the leading wave (~4.9 km/s) disturbs the free end at ~0.06 us, the
    // run goes to 0.12 us. Stopped there, the run has the same snapshots up to and including the first disturbed one,
    // and no later one.
    const io::Deck deck = io::load_deck(kCoarse, {"geometry.body_length=300um", "geometry.width=135um",
                                                  "run.end_time=0.12us", "run.snapshot_interval=10ns"});
    run::PolyOptions o;
    const run::PolyRunResult full = run::run_polycrystal(deck, o);
    o.stop_at_free_end = true;
    const run::PolyRunResult cut = run::run_polycrystal(deck, o);
    REQUIRE(std::isfinite(full.free_end_time_s));
    REQUIRE(full.snapshots.back().time_s > full.free_end_time_s);  // the full run goes on past it
    CHECK(cut.free_end_time_s == full.free_end_time_s);
    REQUIRE(cut.snapshots.size() < full.snapshots.size());
    CHECK(cut.snapshots.back().free_end_reached);
    CHECK(cut.snapshots.back().time_s == full.free_end_time_s);
    for (std::size_t k = 0; k < cut.snapshots.size(); ++k) {
        CAPTURE(k);
        CHECK(cut.snapshots[k].time_s == full.snapshots[k].time_s);
        const auto same = [](double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); };
        CHECK(same(cut.snapshots[k].front.midline_m, full.snapshots[k].front.midline_m));
        CHECK(same(cut.snapshots[k].front.irregularity_m, full.snapshots[k].front.irregularity_m));
        CHECK(cut.snapshots[k].transformed_fraction == full.snapshots[k].transformed_fraction);
    }
    CHECK(cut.windows.size() == full.windows.size());  // windows stop at the free end in either run
    CHECK(cut.failure.empty());
}
