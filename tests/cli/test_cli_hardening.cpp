// Issue 10: the failure classes a careless or hostile user found, each through the binary. Every case here failed
// before the hardening (a crash, exit 0 with a wrong or NaN result, a shell command run, a checkpoint lost).
#include "dem/watchdog.hpp"
#include "io/checkpoint_archive.hpp"
#include "io/deck.hpp"
#include "io/hdf5_file.hpp"
#include "run/build_simulation.hpp"
#include "run/checkpoint.hpp"
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <fmt/format.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <type_traits>
#include <cstdlib>

using shockdem::test::count_lines;
using shockdem::test::expect_input_error;
using shockdem::test::run_shockdem;
using shockdem::test::slurp;
namespace fs = std::filesystem;
using namespace shockdem;

namespace {

const std::string kSource = SHOCKDEM_SOURCE_DIR;
const std::string kFlyer = kSource + "/cases/flyer_alpha.toml";
const std::vector<std::string> kSmallSets = {"geometry.flyer_length=200um", "geometry.target_length=400um",
                                             "run.snapshot_interval=10ns", "run.checkpoint_every=0", "run.end_time=20ns"};

std::string sets_args(const std::vector<std::string>& sets) {
    std::string s;
    for (const auto& x : sets) s += " --set " + x;
    return s + " --quiet";
}

fs::path scratch(const std::string& name) { return shockdem::test::scratch_dir("test_cli_hardening", name); }

// Rewrites `ckpt` into `out` after `edit(sim)`: a checkpoint as a damaged file or a hostile user would leave it.
template <class Edit>
void tampered_copy(const fs::path& ckpt, const fs::path& out, Edit edit) {
    const io::Deck deck = io::load_deck(kFlyer, kSmallSets);
    run::BuiltSimulation b = run::build_simulation(deck);
    run::RunCounters c;
    {
        io::CheckpointReader r(ckpt);
        run::serialize(r, *b.sim, c, b.coupling.get());
    }
    edit(*b.sim);
    io::CheckpointWriter w(out);
    run::serialize(w, *b.sim, c, b.coupling.get());
    w.commit();
}

fs::path small_run(const std::string& name) {
    const auto dir = scratch(name);
    const auto r = run_shockdem("run " + kFlyer + sets_args(kSmallSets) + " --out " + (dir / "a").string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    return dir;
}

} // namespace

TEST_CASE("a checkpoint with a NaN coordinate is refused naming the dataset, no crash", "[cli][hardening][restart]") {
    const auto dir = small_run("nan_ckpt");
    tampered_copy(dir / "a/checkpoint.h5", dir / "nan.h5",
                  [](dem::Simulation& s) { s.particles().x[7] = std::numeric_limits<double>::quiet_NaN(); });
    expect_input_error("run " + kFlyer + sets_args(kSmallSets) + " --set run.end_time=40ns --out " + (dir / "b").string() +
                           " --restart " + (dir / "nan.h5").string(),
                       "nan.h5: checkpoint dataset /particles/x has nan at index 7");
    // Nothing half-written is left behind by the refused restart.
    CHECK_FALSE(fs::exists(dir / "b/particles_000000.h5"));
}

TEST_CASE("a tampered /step (negative, 2^62, inconsistent with the time) is refused", "[cli][hardening][restart]") {
    const auto dir = small_run("step_ckpt");
    for (const std::int64_t bad : {std::int64_t{-5}, std::int64_t{1} << 62, std::int64_t{3}}) {
        INFO(bad);
        tampered_copy(dir / "a/checkpoint.h5", dir / "step.h5", [bad](dem::Simulation& s) {
            s.visit_state([bad](const char* name, auto& v) {
                if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::int64_t>)
                    if (std::string(name) == "step") v = bad;
            });
        });
        expect_input_error("run " + kFlyer + sets_args(kSmallSets) + " --set run.end_time=40ns --out " +
                               (dir / "b").string() + " --restart " + (dir / "step.h5").string(),
                           "step.h5: checkpoint");
    }
}

TEST_CASE("a checkpoint of another deck is refused naming the first differing key", "[cli][hardening][restart]") {
    const auto dir = small_run("foreign_ckpt");
    const std::string ckpt = (dir / "a/checkpoint.h5").string();
    // The same deck with another damping: same element count, another run.
    expect_input_error("run " + kFlyer + sets_args(kSmallSets) + " --set bond_law.damping_ratio=0.2 --out " +
                           (dir / "b").string() + " --restart " + ckpt,
                       "checkpoint of another deck: key 'bond_law.damping_ratio' is 0.2");
    // The wall deck, cut to the same size.
    expect_input_error("run " + kSource + "/cases/wall_alpha.toml --set geometry.body_length=600um --quiet --out " +
                           (dir / "c").string() + " --restart " + ckpt,
                       "checkpoint of another deck: key '");
    // A longer end_time is what a restart is for: accepted.
    const auto ok = run_shockdem("run " + kFlyer + sets_args(kSmallSets) + " --set run.end_time=30ns --out " +
                                 (dir / "a").string() + " --restart " + ckpt);
    INFO(ok.err);
    CHECK(ok.exit_code == 0);
}

TEST_CASE("a deck over 64 KiB checkpoints and restarts", "[cli][hardening][restart]") {
    const auto dir = scratch("big_deck");
    std::string text = slurp(kFlyer);
    text.replace(text.find("../materials/iron.toml"), 22, kSource + "/materials/iron.toml");
    text = "# " + std::string(70 * 1024, 'x') + "\n" + text;
    const auto deck = dir / "big.toml";
    std::ofstream(deck) << text;
    const auto r = run_shockdem("run " + deck.string() + sets_args(kSmallSets) + " --out " + (dir / "o").string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(fs::exists(dir / "o/checkpoint.h5"));
    CHECK_FALSE(fs::exists(dir / "o/checkpoint.h5.tmp"));
    const auto r2 = run_shockdem("run " + deck.string() + sets_args(kSmallSets) + " --set run.end_time=30ns --out " +
                                 (dir / "o").string() + " --restart " + (dir / "o/checkpoint.h5").string());
    INFO(r2.err);
    CHECK(r2.exit_code == 0);
}

TEST_CASE("SIGTERM during poly writes the study of the runs that finished and exits 143", "[cli][hardening][signal]") {
    // Issue 20: a SIGTERM killed `poly` with everything it had computed. Now the runs in flight stop, none starts, and
    // the study of the finished ones is written (summary.md marked) before the one-line exit 128 + 15. 200 quick seeds
    // (~0.3 s each): the signal goes 0.3 s after the first progress line, so some have finished and most have not.
    const auto dir = scratch("sigterm_poly");
    const std::string out = (dir / "study").string(), err_file = (dir / "err.txt").string();
    const std::string status_file = (dir / "status.txt").string();
    const std::string cmd = fmt::format(
        "'{}' poly {}/cases/poly_coarse.toml --quick --seeds 200 --orders 1 --jobs 1 --no-png --out {} >/dev/null 2>{} & "
        "pid=$!; n=0; while ! grep -q 'done (' '{}' 2>/dev/null && [ $n -lt 1200 ]; do sleep 0.05; n=$((n+1)); done; "
        "sleep 0.3; kill -TERM $pid; wait $pid; echo $? > '{}'",
        SHOCKDEM_BINARY, kSource, out, err_file, err_file, status_file);
    REQUIRE(std::system(cmd.c_str()) == 0);
    const int code = std::stoi(slurp(status_file));
    const std::string err = slurp(err_file);
    INFO(err);
    REQUIRE(code == 128 + SIGTERM);
    // the progress lines, then one line for the interruption
    CHECK_THAT(err, Catch::Contains("shockdem: interrupted by signal 15: "));
    CHECK_THAT(err, Catch::Contains(" of 200 runs finished; their study is written in"));
    CHECK(err.find("shockdem:") == err.rfind("shockdem:"));
    const std::string md = slurp(out + "/summary.md");
    CHECK_THAT(md, Catch::Contains("Interrupted by signal 15:"));
    CHECK(fs::exists(out + "/poly.h5"));
    CHECK(fs::exists(out + "/irregularity.csv"));
}

TEST_CASE("SIGTERM mid-run writes a checkpoint that restarts bit-identically", "[cli][hardening][signal]") {
    const auto dir = scratch("sigterm");
    // The shipped deck at full size to 3 us: ~3 s of stepping on one core here. The signal is sent 0.3 s after the
    // run's first snapshot exists, so it lands mid-run however long the process takes to start on a loaded machine
    // (a fixed 0.6 s after launch once arrived before the handler was installed under a loaded `ctest -j2`, and the
    // default action killed the process). The shell waits for the run and leaves its exit status in status.txt.
    const std::string deck = kFlyer + " --quiet --set run.checkpoint_every=0 --set run.end_time=3us";
    const std::string a = (dir / "continuous").string(), b = (dir / "killed").string();
    const std::string status_file = (dir / "status.txt").string();
    const std::string kill_cmd = fmt::format(
        "'{}' run {} --out {} >/dev/null 2>{} & pid=$!; n=0; while [ ! -e '{}/particles_000000.h5' ] && [ $n -lt 600 ]; "
        "do sleep 0.05; n=$((n+1)); done; sleep 0.3; kill -TERM $pid; wait $pid; echo $? > '{}'",
        SHOCKDEM_BINARY, deck, b, (dir / "err.txt").string(), b, status_file);
    REQUIRE(std::system(kill_cmd.c_str()) == 0);  // std::system runs it with /bin/sh
    const int code = std::stoi(slurp(status_file));
    const std::string err = slurp((dir / "err.txt").string());
    INFO(err);
    REQUIRE(code == 128 + SIGTERM);
    CHECK(count_lines(err) == 1);
    CHECK_THAT(err, Catch::Contains("interrupted by signal 15 at step"));
    REQUIRE(fs::exists(b + "/checkpoint.h5"));
    CHECK_FALSE(fs::exists(b + "/checkpoint.h5.tmp"));
    const auto step_killed = io::h5::File::open_read(b + "/checkpoint.h5").read<std::int64_t>("/step")[0];
    const auto r1 = run_shockdem("run " + deck + " --out " + a);
    REQUIRE(r1.exit_code == 0);
    auto fa = io::h5::File::open_read(a + "/checkpoint.h5");
    REQUIRE(step_killed > 0);
    REQUIRE(step_killed < fa.read<std::int64_t>("/step")[0]);
    const auto r2 = run_shockdem("run " + deck + " --out " + b + " --restart " + b + "/checkpoint.h5");
    INFO(r2.err);
    REQUIRE(r2.exit_code == 0);
    auto fb = io::h5::File::open_read(b + "/checkpoint.h5");
    const auto names = fa.datasets();
    CHECK(names == fb.datasets());
    for (const auto& name : names) {
        INFO(name);
        CHECK(fa.read_bytes(name) == fb.read_bytes(name));
    }
    CHECK(slurp(a + "/timeseries.csv") == slurp(b + "/timeseries.csv"));
    CHECK(slurp(a + "/particles.xdmf") == slurp(b + "/particles.xdmf"));
    // Snapshots and index are renamed into place: no temporary is left in either directory.
    for (const auto& d : {a, b})
        for (const auto& e : fs::directory_iterator(d)) CHECK(e.path().extension() != ".tmp");
}

TEST_CASE("the stability watchdog names the element: non-finite, out of the box, runaway energy", "[hardening][watchdog]") {
    const io::Deck deck = io::load_deck(kFlyer, kSmallSets);
    auto fresh = [&] { return run::build_simulation(deck); };
    {
        auto b = fresh();
        const dem::StabilityWatchdog w(*b.sim, deck.run.end_time_s);
        CHECK_NOTHROW(w.check_state(*b.sim));
        CHECK_NOTHROW(w.check_energy(*b.sim, b.sim->totals()));
        b.sim->particles().vx[11] = std::numeric_limits<double>::quiet_NaN();
        CHECK_THROWS_WITH(w.check_state(*b.sim), Catch::Contains("element id " + std::to_string(b.sim->particles().id[11])) &&
                                                     Catch::Contains("non-finite"));
    }
    {
        auto b = fresh();
        const dem::StabilityWatchdog w(*b.sim, deck.run.end_time_s);
        // The bodies span 600 um; the margin is that plus c_L * 20 ns (~0.1 mm): 1 m is far outside.
        b.sim->particles().x[5] = 1.0;
        CHECK_THROWS_WITH(w.check_state(*b.sim), Catch::Contains("left the box"));
    }
    {
        auto b = fresh();
        const dem::StabilityWatchdog w(*b.sim, deck.run.end_time_s);
        // One element at 1000x the impact speed: 1e6 / N (N ~ 230) times the impact's kinetic energy.
        b.sim->particles().vx[3] = 5.0e5;
        CHECK_THROWS_WITH(w.check_energy(*b.sim, b.sim->totals()),
                          Catch::Contains("element id " + std::to_string(b.sim->particles().id[3])) &&
                              Catch::Contains("conserved energy drifted"));
    }
}

TEST_CASE("plot paths reach the script verbatim: no shell, a failed script is exit 1", "[cli][hardening][plot]") {
    const auto dir = scratch("plot");
    // A stand-in interpreter that records its arguments (one per line) and exits with $FAKE_RC.
    const auto fake = dir / "fake_python.sh";
    std::ofstream(fake) << "#!/bin/sh\nfor a in \"$@\"; do printf '%s\\n' \"$a\"; done > \"$FAKE_ARGS\"\nexit ${FAKE_RC:-0}\n";
    fs::permissions(fake, fs::perms::owner_all);
    const std::string png = (dir / "a'; touch PWNED; echo '$(touch PWNED2).png").string();
    const std::string env = "cd '" + dir.string() + "' && SHOCKDEM_PYTHON='" + fake.string() + "' FAKE_ARGS='" +
                            (dir / "args.txt").string() + "' ";
    // The path travels in an environment variable: the test's own shell expands "$PLOT_PATH" once and never
    // evaluates its content; only a shell inside shockdem could run the commands in it.
    ::setenv("PLOT_PATH", png.c_str(), 1);
    auto run = [&](const std::string& rc) {
        const std::string cmd = env + "FAKE_RC=" + rc + " '" + SHOCKDEM_BINARY +
                                "' element --p-history '0:0,100:20' --plot \"$PLOT_PATH\" >/dev/null 2>err.txt";
        const int status = std::system(cmd.c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    CHECK(run("0") == 0);
    CHECK_FALSE(fs::exists(dir / "PWNED"));
    CHECK_FALSE(fs::exists(dir / "PWNED2"));
    CHECK_THAT(slurp((dir / "args.txt").string()), Catch::Contains("\n" + png + "\n"));
    CHECK(run("3") == 1);
    const std::string err = slurp((dir / "err.txt").string());
    CHECK(count_lines(err) == 1);
    CHECK_THAT(err, Catch::Contains("--plot: plotting script plot_hysteresis.py failed (exit 3)"));
}

TEST_CASE("an unstable run stops with exit 1 naming step and element, no NaN written", "[cli][hardening][watchdog]") {
    const auto dir = scratch("unstable");
    // 10 km/s impact at a Courant number near the linear Verlet limit: compression stiffens the bonds past it.
    const auto r = run_shockdem("run " + kFlyer + sets_args(kSmallSets) +
                                " --set geometry.impact_speed=10km/s --set run.courant=0.86 --set bond_law.damping_ratio=0 "
                                "--set run.end_time=100ns --out " + (dir / "o").string());
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(count_lines(r.err) == 1);
    CHECK_THAT(r.err, Catch::Contains("diverged"));
    const std::string ts = slurp((dir / "o/timeseries.csv").string());
    CHECK(ts.find("nan") == std::string::npos);
    CHECK(ts.find("inf") == std::string::npos);
    CHECK(r.out.find("nan") == std::string::npos);
}

TEST_CASE("scripts/dev.sh: run and build install no test-only package (ParaView is the test job's)", "[cli][hardening]") {
    // Issue 20: `dev.sh run` installed paraview and python3-paraview (~540 MB) that only the test suite uses.
    const std::string sh = slurp(kSource + "/scripts/dev.sh");
    const auto block = [&](const std::string& start) {
        const auto a = sh.find(start);
        REQUIRE(a != std::string::npos);
        return sh.substr(a, sh.find(')', a) - a);
    };
    const std::string main_packages = block("\npackages=("), test_packages = block("\ntest_packages=(");
    // Issue 21: the serial build, the default, needs no MPI; OpenMPI is the test job's (its MPI build) and `dev.sh mpi`'s.
    for (const char* p : {"paraview", "python3-paraview", "python3-mpmath", "hdf5-tools", "libopenmpi-dev", "openmpi-bin"}) {
        INFO(p);
        CHECK(main_packages.find(p) == std::string::npos);
        CHECK(test_packages.find(p) != std::string::npos);
    }
    const auto run_case = sh.substr(sh.find("\n  run)"), 120), build_case = sh.substr(sh.find("\n  build)"), 120);
    CHECK_THAT(run_case, Catch::Contains("install_missing \"${packages[@]}\"\n"));
    CHECK_THAT(build_case, Catch::Contains("install_missing \"${packages[@]}\"\n"));
    CHECK_THAT(sh.substr(sh.find("\n  test)"), 160), Catch::Contains("\"${test_packages[@]}\""));
}
