// `shockdem converge` through the binary: bad options exit 2 with one line naming the option; a tiny real Courant
// sweep gives sane rows, and the same numbers for any --jobs.
#include "run_cli.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <vector>

using shockdem::test::count_lines;
using shockdem::test::expect_input_error;
using shockdem::test::run_shockdem;
using shockdem::test::has_non_finite_word;
using shockdem::test::scratch_dir;
using shockdem::test::slurp;

namespace {

const std::string kSource = SHOCKDEM_SOURCE_DIR;
const std::string kAlpha = kSource + "/cases/flyer_alpha.toml";

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) out.push_back(cell);
    if (!line.empty() && line.back() == ',') out.emplace_back();
    return out;
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    std::string l;
    while (std::getline(ss, l)) out.push_back(l);
    return out;
}

// The index of a CSV header's column; fails the test case if there is none.
std::size_t column(const std::vector<std::string>& head, const std::string& name) {
    for (std::size_t i = 0; i < head.size(); ++i)
        if (head[i] == name) return i;
    FAIL("no column " << name);
    return 0;
}

} // namespace

TEST_CASE("converge: bad options exit 2 with one line naming the option", "[cli][converge][errors]") {
    const std::string base = "converge " + kAlpha + " --speed 500 ";
    expect_input_error(base + "--bogus 1", "--bogus");
    expect_input_error("converge " + kAlpha, "--speed");
    expect_input_error(base.substr(0, base.find("500")) + "fast", "--speed");
    expect_input_error(base + "--courant ''", "--courant");
    expect_input_error(base + "--courant 0.1,abc", "--courant");
    expect_input_error(base + "--courant 0.1,0.9", "--courant");
    expect_input_error(base + "--courant 0", "--courant");
    expect_input_error(base + "--diameters 9,0", "--diameters");
    expect_input_error(base + "--diameters -4.5", "--diameters");
    expect_input_error(base + "--diameters 9,", "--diameters");
    expect_input_error(base + "--tau sometimes", "--tau");
    expect_input_error(base + "--jobs 0", "--jobs");
    expect_input_error(base + "--format xml", "--format");
}

TEST_CASE("converge: a quick Courant sweep of the alpha flyer plate", "[cli][converge]") {
    // Transition off, --quick plates, two Courant numbers at d = 9 um and one diameter (the deck's): two distinct
    // runs; the diameter row is the Courant-0.1 run again.
    const std::string args = "converge " + kAlpha + " --speed 500 --quick --courant 0.1,0.05 --diameters 9 "
                             "--tau fixed --format csv --quiet";
    const auto r1 = run_shockdem(args + " --jobs 1");
    REQUIRE(r1.exit_code == 0);
    INFO(r1.err);
    const auto rows = lines(r1.out);
    REQUIRE(rows.size() == 4);  // header + 2 Courant rows + 1 diameter row
    const auto head = split(rows[0]);
    auto col = [&](const std::string& name) { return column(head, name); };
    const auto a = split(rows[1]), b = split(rows[2]), d = split(rows[3]);
    CHECK(a[col("sweep")] == "courant");
    CHECK(d[col("sweep")] == "diameter");
    CHECK(a[col("tau_rule")] == "none");
    CHECK(a[col("waves")] == "1");  // 500 m/s into alpha iron, transition off: a single shock (no transition, no plasticity)
    const double us1 = std::stod(a[col("us_km_s")]), us2 = std::stod(b[col("us_km_s")]);
    const double up1 = std::stod(a[col("up_km_s")]);
    // Sane: Us near the alpha Hugoniot, 4.59 + 1.31 up ~ 4.92 km/s at up = 0.25 km/s (docs/shock-analysis.md), and
    // up = v / 2 for equal plates; 5 % bounds catch a broken run, not model detail.
    CHECK(us1 == Approx(4.92).epsilon(0.05));
    CHECK(up1 == Approx(0.25).epsilon(0.05));
    // The mechanics' time-step error is tiny: velocity Verlet's error is O((C d / c_L)^2 omega^2) per period and the
    // front speed is set by the lattice's Hugoniot, not by dt (the Rankine-Hugoniot checks agree to <= 0.05 % at
    // C = 0.1); what moves Us between C = 0.1 and 0.05 is the front fit on binned profiles. 2 % is the brief's bound,
    // ~40 times the agreement seen at C = 0.1.
    CHECK(us2 == Approx(us1).epsilon(0.02));
    // The diameter sweep's row at the deck's d and Courant is the same run as the Courant-0.1 row.
    CHECK(d[col("us_km_s")] == a[col("us_km_s")]);
    // Differences block on stderr: one diff row for the Courant sweep, none for one diameter; no orders (2 points).
    int diff_rows = 0;
    for (const auto& l : lines(r1.err))
        if (l.rfind("courant,none,diff,", 0) == 0) ++diff_rows;
    CHECK(diff_rows == 1);
    // Results do not depend on the number of threads.
    const auto r2 = run_shockdem(args + " --jobs 2");
    REQUIRE(r2.exit_code == 0);
    CHECK(r2.out == r1.out);
    // --tau on a deck without transition is ignored, with a note.
    CHECK_THAT(r1.err, Catch::Contains("--tau is ignored"));
}

namespace {
const std::string kCoarse = kSource + "/cases/poly_coarse.toml";
// 405 um x 90 um (two grains of the coarse size; 10 and 20 rows at 9 and 4.5 um) to 40 ns: about 500 and 2000
// elements, a few hundred steps each.
const std::string kTinyPoly = " --set geometry.body_length=405um --set geometry.width=90um --set run.end_time=40ns "
                              "--set run.snapshot_interval=10ns";
} // namespace

TEST_CASE("converge on a polycrystal: bad options exit 2 with one line naming the option", "[cli][converge][poly][errors]") {
    const std::string base = "converge " + kCoarse + " --speed 700 ";
    expect_input_error(base + "--seeds 0", "--seeds");
    expect_input_error(base + "--seeds many", "--seeds");
    expect_input_error(base + "--orders 3", "--orders");
    expect_input_error(base + "--orders 1,x", "--orders");
    expect_input_error(base + "--diameters 9,7", "--diameters");  // 540 um is not a whole number of 7 um rows
    expect_input_error(base + "--diameters 9,-1", "--diameters");
    expect_input_error(base + "--courant 0.9", "--courant");
    expect_input_error(base + "--tau sometimes", "--tau");
    expect_input_error(base + "--no-png", "--no-png");  // figures only go to --out
    expect_input_error(base + "--quick --out /proc/no/such/dir", "output directory");
    // The polycrystal-only options on a flyer deck.
    expect_input_error("converge " + kAlpha + " --speed 500 --seeds 2", "--seeds");
    expect_input_error("converge " + kAlpha + " --speed 500 --out /tmp/x", "--out");
}

TEST_CASE("converge on a polycrystal where every run stops at once: exit 1 naming the speed", "[cli][converge][poly][errors]") {
    // At 6000 m/s into the mirror wall the first elements are torn into tension beyond the EOS domain in the first
    // step (p < -31.7 GPa), so no run reaches an analysed snapshot: an empty table with exit 0 would read as a result.
    const auto r = run_shockdem("converge " + kCoarse + " --speed 6000 --diameters 9 --seeds 1 --tau fixed --format csv "
                                "--quiet" + kTinyPoly);
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("no run at 6000 m/s gave any statement") != std::string::npos);
}

TEST_CASE("converge on a tiny polycrystal: the statements per d, the CSV header, the files", "[cli][converge][poly]") {
    const auto dir = scratch_dir("cli_converge", "poly");
    const std::string args = "converge " + kCoarse + " --speed 700 --diameters 9,4.5 --seeds 2 --tau fixed --format csv "
                             "--quiet --no-png" + kTinyPoly + " --out " + dir.string();
    const auto r1 = run_shockdem(args + " --jobs 1");
    INFO(r1.err);
    REQUIRE(r1.exit_code == 0);
    const auto rows = lines(r1.out);
    REQUIRE(rows.size() == 3);  // header + d = 9 and 4.5 um (order 1, tau fixed)
    const auto head = split(rows[0]);
    auto col = [&](const std::string& name) { return column(head, name); };
    // The columns the issue asks for, and the ones the figures read.
    for (const char* c : {"diameter_um", "courant", "order", "seeds", "elements", "irregularity_growth",
                          "irregularity_growth_spread", "irregularity_at_common_um", "gb_front_preference",
                          "gb_front_preference_spread", "critical_pressure_GPa", "critical_pressure_spread_GPa",
                          "gb_share_early", "gb_early_enrichment", "wall_s", "common_distance_um", "tau_rule", "sweep"})
        CHECK_NOTHROW(col(c));
    const auto a = split(rows[1]), b = split(rows[2]);
    CHECK(a[col("diameter_um")] == "9");
    CHECK(b[col("diameter_um")] == "4.5");
    CHECK(a[col("seeds")] == "2");
    CHECK(a[col("tau_rule")] == "fixed");
    // The same box with half the diameter: about 4x the elements (the lattice share is (9/4.5)^2; fillers and
    // the cut at the cell edges move it by a few %, so 3.5-4.5 catches a box that scaled with d, not packing detail).
    const double ratio = std::stod(b[col("elements")]) / std::stod(a[col("elements")]);
    CHECK(ratio > 3.5);
    CHECK(ratio < 4.5);
    // One common distance for both diameters (the same order).
    CHECK(a[col("common_distance_um")] == b[col("common_distance_um")]);
    // stderr: a verdict row per statement in the changes block.
    int verdicts = 0;
    for (const auto& l : lines(r1.err))
        if (l.rfind("diameter,fixed,1,", 0) == 0 && l.find(",verdict,") != std::string::npos) ++verdicts;
    CHECK(verdicts == 6);
    for (const char* f : {"convergence.csv", "changes.csv", "per_seed.csv", "summary.md"}) CHECK(std::filesystem::exists(dir / f));
    CHECK(count_lines(slurp((dir / "per_seed.csv").string())) == 5);  // header + 2 diameters x 2 seeds
    CHECK(slurp((dir / "convergence.csv").string()) == r1.out);
    CHECK_FALSE(has_non_finite_word(r1.out));
    // Results do not depend on the number of parallel runs (every column but the wall time).
    const auto r2 = run_shockdem(args + " --jobs 2");
    REQUIRE(r2.exit_code == 0);
    auto without_wall = [&](const std::string& out) {
        std::vector<std::vector<std::string>> t;
        for (const auto& l : lines(out)) {
            auto c = split(l);
            c.erase(c.begin() + static_cast<long>(col("wall_s")));
            t.push_back(c);
        }
        return t;
    };
    CHECK(without_wall(r2.out) == without_wall(r1.out));
}
