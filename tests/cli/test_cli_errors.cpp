// The CLI's bad-input contract: one line on stderr, exit code 2, no stack trace or abort.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <fstream>

using shockdem::test::count_lines;
using shockdem::test::expect_input_error;
using shockdem::test::run_shockdem;


TEST_CASE("unknown subcommands and options exit 2 with one line", "[cli][errors]") {
    expect_input_error("frobnicate", "frobnicate");
    expect_input_error("thermo point --p 10 --T 300 --bogus 1", "--bogus");
    expect_input_error("thermo point --p 10", "--T");
    expect_input_error("thermo point --p --T 300", "--p");
    expect_input_error("thermo point --p ten --T 300", "ten");
    expect_input_error("thermo point --p 10 --T 300 --format xml", "xml");
    // A flag given a value other than its own (CLI11 reads `--flag=3` as true unless told not to).
    expect_input_error("bench mechanics --n 100 --steps 1 --memory=3", "memory was given a disallowed flag override");
    expect_input_error("verify --only thermo.table1 --quiet=no", "quiet was given a disallowed flag override");
}

TEST_CASE("out-of-range numbers exit 2 with the option and the limit", "[cli][errors]") {
    expect_input_error("thermo point --p 10 --T 0", "--T: temperature must be a positive");
    expect_input_error("thermo point --p 10 --T -5", "--T: must be a number in [0, 100000] K, got '-5'");  // at the door
    expect_input_error("thermo point --p -40 --T 300", "--p: pressure must exceed -31.73 GPa");
    expect_input_error("thermo boundary --T-from 300 --T-to 200 --T-step 10", "--T-to");
    expect_input_error("thermo boundary --T-from 300 --T-to 400 --T-step 0", "--T-step");
    expect_input_error("thermo threshold --dG 13.4", "exactly one of --T");
    expect_input_error("thermo threshold --dG 13.4 --isentrope gamma", "unknown phase 'gamma'");
    expect_input_error("thermo threshold --dG 13.4 --p 13 --T 300", "either --dG");
}

TEST_CASE("bad material files exit 2 naming file, line and key", "[cli][errors]") {
    expect_input_error("thermo point --p 10 --T 300 --material /nonexistent.toml", "/nonexistent.toml: cannot open");
    const std::string bad = "/tmp/shockdem_test_bad_material.toml";
    {
        std::ofstream f(bad);
        f << "[material]\nname = \"x\"\nnonsense = = 3\n";
    }
    expect_input_error("thermo point --p 10 --T 300 --material " + bad, bad + ":3:");
    std::remove(bad.c_str());
}

TEST_CASE("a threshold with no solution is a one-line error, exit 1", "[cli][errors]") {
    // 9000 J/g is inside --dG's range (|dG| <= 1e4 J/g) but above dG at 1 TPa (3913 J/g at 300 K)
    const auto r = run_shockdem("thermo threshold --dG 9000 --T 300");
    CHECK(r.exit_code == 1);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains("no pressure with dG"));
}

TEST_CASE("the serial build started as one of several MPI ranks refuses instead of running on each", "[cli][errors][mpi]") {
    // What mpirun / srun put in every rank's environment (docs/mpi.md); the serial build never initialises MPI, so it
    // reads the launch from there. The MPI build (build-mpi/) is tested under a real mpirun (tests/cli/test_cli_mpi.cpp):
    // given these variables without a launcher it would try to join a launch that does not exist.
#ifdef SHOCKDEM_MPI_BUILD
    WARN("the binary under test is the MPI build: its refusal is tested under mpirun (test_cli_mpi)");
    return;
#endif
    for (const std::string env : {"OMPI_COMM_WORLD_SIZE=4", "PMI_SIZE=2"}) {
        INFO(env);
        const auto r = shockdem::test::run_shockdem_prefixed(env + " ", "hugoniot cases/flyer_plate.toml --speeds 400");
        CHECK(r.exit_code == 2);
        CHECK(r.out.empty());
        CHECK(r.err.find("is the serial build (SHOCKDEM_MPI=OFF) but was started as one of") != std::string::npos);
    }
    // One rank of one is a plain process.
    const auto one = shockdem::test::run_shockdem_prefixed("OMPI_COMM_WORLD_SIZE=1 ", "thermo point --p 10 --T 300");
    CHECK(one.exit_code == 0);
}
