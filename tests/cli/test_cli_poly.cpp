// shockdem build and shockdem poly: the bad-input contract for grain parameters, the model file, and a tiny study.
#include "run_cli.hpp"

#include <fmt/format.h>

using namespace shockdem::test;

namespace {
std::string deck(const std::string& name) { return std::string(SHOCKDEM_SOURCE_DIR) + "/cases/" + name + ".toml"; }
const std::string kQuick = "--set geometry.body_length=810um --set geometry.width=135um";
} // namespace

TEST_CASE("build refuses bad grain parameters with one line and exit 2", "[cli][poly]") {
    const std::string d = deck("poly_coarse") + " --out /tmp/never.h5 --no-png " + kQuick;
    // The deck gives mean_size; count is the other spelling, so both at once is an error of its own.
    expect_input_error("build " + d + " --set grains.count=0", "exactly one of 'count' and 'mean_size'");
    // No grains: a deck with count = 0.
    {
        const auto dir = scratch_dir("cli_poly", "bad");
        std::string text = slurp(deck("poly_coarse"));
        text.replace(text.find("mean_size"), text.find('\n', text.find("mean_size")) - text.find("mean_size"), "count = 0");
        text.replace(text.find("../materials"), 2, std::string(SHOCKDEM_SOURCE_DIR));
        std::ofstream(dir / "zero.toml") << text;
        expect_input_error("build " + (dir / "zero.toml").string() + " --out /tmp/never.h5 --no-png",
                           "number of grains must be at least 1");
    }
    expect_input_error("build " + d + " --set grains.mean_size=17um", "below two element diameters");
    expect_input_error("build " + d + " --set grains.filler_ratio=0", "filler diameter ratio");
    expect_input_error("build " + d + " --set grains.filler_ratio=1", "filler diameter ratio");
    expect_input_error("build " + d + " --set grains.seed=-1", "seed");
    expect_input_error("build " + d + " --set grains.gap_tolerance=0.5", "gap tolerance");
    expect_input_error("build " + deck("flyer_alpha") + " --out /tmp/never.h5", "makes polycrystal models");
}

TEST_CASE("build writes the model as HDF5 + XDMF", "[cli][poly]") {
    const auto dir = scratch_dir("cli_poly", "build");
    const auto out = dir / "model.h5";
    const auto r = run_shockdem("build " + deck("poly_fine") + " --no-png " + kQuick + " --out " + out.string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("24 grains"));
    CHECK(std::filesystem::exists(out));
    CHECK(std::filesystem::exists(dir / "model.xdmf"));
    CHECK_THAT(slurp((dir / "model.xdmf").string()), Catch::Contains("boundary"));
}

TEST_CASE("poly runs a tiny study and writes its tables", "[cli][poly]") {
    const auto dir = scratch_dir("cli_poly", "poly");
    // 405 um x 90 um, 2 grains of the coarse size... kept above 2 d: mean size 136 um -> count 2.
    const auto r = run_shockdem("poly " + deck("poly_coarse") +
                                " --no-png --seeds 2 --jobs 2 --set geometry.body_length=405um --set geometry.width=90um "
                                "--set run.end_time=40ns --set run.snapshot_interval=10ns --out " + dir.string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* f : {"summary.md", "irregularity.csv", "gb_statistics.csv", "pressure_lambda.csv", "poly.h5",
                          "front_lines.csv", "irregularity_binned.csv", "pressure_lambda_curve.csv"})
        CHECK(std::filesystem::exists(dir / f));
    // Two seeds x 5 snapshots (0, 10, 20, 30, 40 ns) + the header.
    CHECK(count_lines(slurp((dir / "irregularity.csv").string())) == 11);
    expect_input_error("poly " + deck("poly_coarse") + " --orders 3 --out " + dir.string(), "--orders");
}
