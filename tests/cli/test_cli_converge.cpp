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
    auto col = [&](const std::string& name) {
        for (std::size_t i = 0; i < head.size(); ++i)
            if (head[i] == name) return i;
        FAIL("no column " << name);
        return std::size_t{0};
    };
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
