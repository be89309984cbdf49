// Sweeps over MPI ranks through the binary under mpirun (run/distributed_runs.hpp, docs/mpi.md): the same table and
// files as one process for any number of ranks (including a rank with no run), the lowest failing run's error reported
// once by rank 0 with its exit code, poly seeds and converge runs likewise, and the commands that do not spread over
// ranks refused.
#include "run_cli.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using shockdem::test::run_shockdem;
using shockdem::test::run_shockdem_prefixed;
using shockdem::test::slurp;

namespace {

const std::string kFlyer = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/flyer_plate.toml";
// The study's plates cut to 600 / 1000 um for 0.15 us: two waves at 800 m/s, a fraction of a second per speed.
const std::string kSmall = " --set geometry.flyer_length=600um --set geometry.target_length=1000um "
                           "--set run.end_time=0.15us --set run.snapshot_interval=10ns --quiet";

// mpirun with n ranks (more than the cores allowed; as root where the test runs as root), killed after 300 s; in
// directory `cwd` when given.
shockdem::test::CliResult run_on_ranks(int n, const std::string& args, const std::string& cwd = "") {
    const std::string prefix = (cwd.empty() ? std::string() : "cd '" + cwd + "' && ") +
                               "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 timeout -s KILL 300 '" +
                               SHOCKDEM_MPIEXEC + "' -n " + std::to_string(n) + " --oversubscribe ";
    return run_shockdem_prefixed(prefix, args);
}

int occurrences(const std::string& text, const std::string& what) {
    int k = 0;
    for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++k;
    return k;
}

std::filesystem::path scratch(const std::string& name) { return shockdem::test::scratch_dir("test_cli_mpi", name); }

bool same_h5(const std::filesystem::path& a, const std::filesystem::path& b) {
    const std::string cmd = "h5diff -q '" + a.string() + "' '" + b.string() + "'";
    return std::system(cmd.c_str()) == 0;
}

} // namespace

TEST_CASE("hugoniot on 2 and 4 ranks writes what one process writes", "[cli][mpi]") {
    // Each in a directory of its own with the same relative --out, so the command line hugoniot.h5 records is the same.
    const std::string args = "hugoniot '" + kFlyer + "' --speeds 400,600,800" + kSmall + " --format csv --out out";
    const auto dir = scratch("hugoniot");
    std::filesystem::create_directories(dir / "one");
    const auto one = run_shockdem_prefixed("cd '" + (dir / "one").string() + "' && ", args);
    REQUIRE(one.exit_code == 0);
    const auto one_out = dir / "one" / "out";
    // 4 ranks for 3 speeds: rank 3 runs nothing and still takes part.
    for (const int n : {2, 4}) {
        INFO(n << " ranks");
        const auto cwd = dir / ("ranks" + std::to_string(n));
        std::filesystem::create_directories(cwd);
        const auto r = run_on_ranks(n, args, cwd.string());
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(r.out == one.out);
        CHECK(slurp((cwd / "out" / "hugoniot.csv").string()) == slurp((one_out / "hugoniot.csv").string()));
        CHECK(same_h5(cwd / "out" / "hugoniot.h5", one_out / "hugoniot.h5"));  // profiles and surface records per speed
    }
}

TEST_CASE("ramp on 2 ranks prints what one process prints", "[cli][mpi]") {
    const std::string args = "ramp '" + kFlyer + "' --strain-rates 1e8,1e9,3e9 --to 20GPa --format csv --quiet";
    const auto one = run_shockdem(args);
    REQUIRE(one.exit_code == 0);
    const auto r = run_on_ranks(2, args);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out == one.out);
}

TEST_CASE("a run's bad input on another rank is reported once by rank 0, exit 2", "[cli][mpi]") {
    // The rate 1 /s (index 1: rank 1's) is refused as too long to run; rank 0's rates run and are not printed.
    const auto r = run_on_ranks(2, "ramp '" + kFlyer + "' --strain-rates 1e8,1,1e9 --to 20GPa --format csv --quiet");
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(occurrences(r.err, "shockdem: --strain-rates: strain rate 1 /s") == 1);
}

TEST_CASE("a refused speed under mpirun: exit 1 naming it, once, the other rows printed", "[cli][mpi]") {
    // 1200 m/s at this size has no steady plateau (a refusal, exit 1); the same with one process.
    const std::string args = "hugoniot '" + kFlyer + "' --speeds 400,1200" + kSmall + " --format csv";
    const auto one = run_shockdem(args);
    const auto r = run_on_ranks(2, args);
    CHECK(one.exit_code == 1);
    CHECK(r.exit_code == 1);
    CHECK(r.out == one.out);
    CHECK(occurrences(r.err, "shockdem: error: hugoniot: no row for 1200 m/s") == 1);
}

TEST_CASE("poly seeds on 2 ranks: the same tables as one process", "[cli][mpi]") {
    // --quick (about 1600 elements to 0.12 us), two seeds: one per rank. The CSV tables and stdout hold no timings
    // (summary.md and poly.h5 do: the runs' wall time).
    const std::string args = "poly '" + std::string(SHOCKDEM_SOURCE_DIR) +
                             "/cases/poly_coarse.toml' --quick --seeds 2 --no-png --quiet --out out";
    const auto dir = scratch("poly");
    std::filesystem::create_directories(dir / "one");
    std::filesystem::create_directories(dir / "ranks2");
    const auto one = run_shockdem_prefixed("cd '" + (dir / "one").string() + "' && ", args);
    REQUIRE(one.exit_code == 0);
    const auto r = run_on_ranks(2, args, (dir / "ranks2").string());
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out == one.out);
    int tables = 0;
    for (const auto& f : std::filesystem::directory_iterator(dir / "one" / "out")) {
        if (f.path().extension() != ".csv") continue;
        ++tables;
        INFO(f.path().filename());
        CHECK(slurp(f.path().string()) == slurp((dir / "ranks2" / "out" / f.path().filename()).string()));
    }
    CHECK(tables >= 5);  // front lines, irregularity (raw and binned), boundary statistics, p-lambda windows and curve
}

TEST_CASE("converge runs on 2 ranks: the same study as one process", "[cli][mpi]") {
    // The flyer plate's --quick study: 7 distinct runs (Courant and both diameter sweeps), spread over the ranks.
    const std::string args = "converge '" + kFlyer + "' --speed 1000 --quick --format csv --quiet";
    const auto one = run_shockdem(args);
    REQUIRE(one.exit_code == 0);
    const auto r = run_on_ranks(2, args);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out == one.out);
    CHECK(r.err == one.err);  // the notes (csv: on stderr) from rank 0 alone
}

TEST_CASE("commands that do not spread over ranks are refused under mpirun", "[cli][mpi]") {
    for (const std::string& cmd : {"build '" + kFlyer + "' --out /tmp/x", std::string("bench thermo")}) {
        INFO(cmd);
        const auto r = run_on_ranks(2, cmd);
        CHECK(r.exit_code == 2);
        CHECK(r.out.empty());
        CHECK(occurrences(r.err, "runs on one rank (only run, 'bench mechanics' and 'bench coupled --steps' decompose") == 1);
    }
}

namespace {
// A column of bench's one-row CSV table.
std::string bench_column(const std::string& csv, const std::string& name) {
    const auto nl = csv.find('\n');
    REQUIRE(nl != std::string::npos);
    std::vector<std::string> head, row;
    const auto split = [](const std::string& line, std::vector<std::string>& out) {
        std::size_t a = 0;
        for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1) out.push_back(line.substr(a, b - a));
        out.push_back(line.substr(a));
    };
    split(csv.substr(0, nl), head);
    std::string second = csv.substr(nl + 1);
    while (!second.empty() && second.back() == '\n') second.pop_back();
    split(second, row);
    REQUIRE(head.size() == row.size());
    for (std::size_t k = 0; k < head.size(); ++k)
        if (head[k] == name) return row[k];
    FAIL("no column " << name);
    return {};
}
} // namespace

TEST_CASE("bench mechanics decomposed over 2 and 3 ranks ends in one process's state, to the bit", "[cli][mpi]") {
    // The state digest hashes every element's id, x, y, vx, vy, fx, fy bits (ranks/slab_domain.hpp: ghosts by global
    // order, pairs summed in one process's order, exact reductions for every contact-list decision). Two workloads:
    // the bench's flyer plates with damping at 2000 m/s (the interface's contacts, rebuilds as the plates compress and
    // part), and the coarse polycrystal into its mirror wall (unequal radii, grain-boundary near pairs, bonds breaking
    // on both sides of a slab boundary).
    const std::string poly = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/poly_coarse.toml";
    for (const auto& [work, steps] : {std::pair<std::string, int>{"--n 5000 --damping 0.2 --speed 2000", 1500},
                                      {"--deck '" + poly + "' --speed 700", 800}}) {
        INFO(work);
        const std::string base = "bench mechanics " + work + " --threads 1 --format csv --steps ";
        const std::string args = base + std::to_string(steps);
        const auto one = run_shockdem(args);
        REQUIRE(one.exit_code == 0);
        const std::string digest = bench_column(one.out, "state_digest");
        CHECK(digest.size() == 16);
        // The digest sees a step more (the test can fail).
        const auto more = run_shockdem(base + std::to_string(steps + 1));
        REQUIRE(more.exit_code == 0);
        CHECK(bench_column(more.out, "state_digest") != digest);
        for (const int n : {2, 3}) {
            INFO(n << " ranks");
            const auto r = run_on_ranks(n, args);
            INFO(r.err);
            REQUIRE(r.exit_code == 0);
            CHECK(bench_column(r.out, "ranks") == std::to_string(n));
            CHECK(bench_column(r.out, "state_digest") == digest);
            CHECK(bench_column(r.out, "contact_builds") == bench_column(one.out, "contact_builds"));
            CHECK(std::stod(bench_column(r.out, "ghosts_per_rank_max")) > 0.0);
        }
    }
}

TEST_CASE("the help text under mpirun is printed once by rank 0", "[cli][mpi]") {
    const auto r = run_on_ranks(2, "hugoniot --help");
    CHECK(r.exit_code == 0);
    CHECK(occurrences(r.out, "Usage:") == 1);
}

TEST_CASE("bench coupled --steps decomposed over 2 and 3 ranks ends in one process's state, to the bit", "[cli][mpi]") {
    // The transition on: the element model works on each rank's owned elements (dem::Simulation::element_particles),
    // the ghosts take their owners' lambda, radius and temperature after each step. The digest adds lambda, T and p.
    // The study's flyer plate at 1000 m/s (two waves, half the target transforming) and the coarse polycrystal at
    // 700 m/s (grain boundaries, breaking bonds, the mirror wall).
    const std::string poly = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/poly_coarse.toml";
    for (const std::string& work : {std::string("--steps 800"), "--deck '" + poly + "' --speed 700 --steps 600"}) {
        INFO(work);
        const std::string args = "bench coupled " + work + " --threads 1 --format csv";
        const auto one = run_shockdem(args);
        REQUIRE(one.exit_code == 0);
        CHECK(std::stod(bench_column(one.out, "transformed_fraction")) > 0.01);  // the transition ran
        for (const int n : {2, 3}) {
            INFO(n << " ranks");
            const auto r = run_on_ranks(n, args);
            INFO(r.err);
            REQUIRE(r.exit_code == 0);
            CHECK(bench_column(r.out, "state_digest_on") == bench_column(one.out, "state_digest_on"));
            CHECK(bench_column(r.out, "state_digest_off") == bench_column(one.out, "state_digest_off"));
            CHECK(bench_column(r.out, "contact_builds_on") == bench_column(one.out, "contact_builds_on"));
        }
    }
    const auto refused = run_on_ranks(2, "bench coupled --format csv");
    CHECK(refused.exit_code == 2);
    CHECK(occurrences(refused.err, "give --steps") == 1);
}

namespace {
// The numbers of a CSV file (header skipped), row by row.
std::vector<std::vector<double>> csv_numbers(const std::string& text) {
    std::vector<std::vector<double>> rows;
    std::istringstream in(text);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::istringstream cells(line);
        for (std::string c; std::getline(cells, c, ',');) row.push_back(std::stod(c));
        rows.push_back(row);
    }
    return rows;
}

// The summary lines of `run` that carry physics (its last line names the speed, the rank count and the files; the
// heat's "net" is a sum of terms that cancel to ~1e-25 J, its rounding is the rank count's).
std::string physics_lines(const std::string& out) {
    std::istringstream in(out);
    std::string line, kept;
    while (std::getline(in, line)) {
        if (line.find("particle-steps/s") != std::string::npos) continue;
        const auto net = line.find(" (net ");
        kept += (net == std::string::npos ? line : line.substr(0, net)) + "\n";
    }
    return kept;
}
} // namespace

namespace {
// Checks every snapshot file of run directory `a` (particles_*.h5) against the same file of `b`, byte for byte;
// returns how many there are.
int same_snapshots(const std::filesystem::path& a, const std::filesystem::path& b) {
    int snapshots = 0;
    for (const auto& e : std::filesystem::directory_iterator(a)) {
        const std::string f = e.path().filename().string();
        if (f.rfind("particles_", 0) != 0) continue;
        ++snapshots;
        INFO(f);
        CHECK(slurp((b / f).string()) == slurp(e.path().string()));
    }
    return snapshots;
}

// The datasets in which two checkpoints differ (h5diff's report), each within 1e-12 of its value (h5diff -p).
std::set<std::string> checkpoint_differences(const std::filesystem::path& a, const std::filesystem::path& b) {
    const auto dir = a.parent_path();
    const std::string report = (dir / "h5diff.txt").string();
    const std::string cmd = "h5diff '" + a.string() + "' '" + b.string() + "' > '" + report + "' 2>&1";
    (void)std::system(cmd.c_str());
    std::set<std::string> names;
    std::istringstream in(slurp(report));
    for (std::string line; std::getline(in, line);)
        if (line.rfind("dataset: <", 0) == 0) names.insert(line.substr(10, line.find('>') - 10));
    // Within relative 1e-12 (h5diff -p: exit 0 when every difference is below it).
    const std::string rel = "h5diff -p 1e-12 '" + a.string() + "' '" + b.string() + "' > /dev/null 2>&1";
    CHECK(std::system(rel.c_str()) == 0);
    return names;
}
} // namespace

TEST_CASE("run decomposed over 2 ranks writes one process's snapshots and prints its summary", "[cli][mpi]") {
    // The flyer plate cut short (two waves) and the coarse polycrystal to 0.1 us (transforming at the wall; too early
    // for a shock measurement). Snapshots gathered to rank 0 in the
    // whole model's order: every particles_*.h5 byte for byte (state, stresses, J, profiles); the summary's waves,
    // energies and fraction alike. The time series and the surface record are sums over ranks: the same within
    // 1e-12 of each column's scale (their last bits depend on the rank count).
    const std::string poly = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/poly_coarse.toml";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"flyer", "run '" + kFlyer + "' --set geometry.flyer_length=600um --set geometry.target_length=1000um "
                  "--set run.end_time=0.15us --set run.snapshot_interval=25ns"},
        {"poly", "run '" + poly + "' --set geometry.impact_speed=700m/s --set run.end_time=0.1us "
                 "--set run.snapshot_interval=25ns"}};
    for (const auto& [name, cmd] : cases) {
        INFO(name);
        const auto dir = scratch("run_" + name);
        const auto one = run_shockdem(cmd + " --threads 1 --quiet --out '" + (dir / "one").string() + "'");
        REQUIRE(one.exit_code == 0);
        const auto two = run_on_ranks(2, cmd + " --threads 1 --quiet --out '" + (dir / "two").string() + "'");
        INFO(two.err);
        REQUIRE(two.exit_code == 0);
        CHECK(physics_lines(two.out).find(name == "flyer" ? "wave 1: Us" : "epsilon mass fraction") != std::string::npos);
        CHECK(physics_lines(two.out) == physics_lines(one.out));
        CHECK(two.out.find("on 2 ranks") != std::string::npos);
        // The polycrystal is balanced on the way (run/load_balance.hpp: at the first snapshot every transforming element
        // sits in slab 0, the ranks' work differs by ~1.8 against the 1.1 that triggers it): the snapshots below hold
        // across the moves.
        if (name == "poly") CHECK(two.out.find(", 0 load balance(s)") == std::string::npos);
        CHECK(same_snapshots(dir / "one", dir / "two") >= 5);
        // The checkpoint is the one a single process writes: the same datasets and values but for the accumulated sums
        // (damping work, model work, the coupling's ledger), whose last bits may be the rank count's.
        const std::set<std::string> sums = {"/dissipated_total", "/model_work", "/coupling/heat_conducted",
                                            "/coupling/heat_conducted_net", "/coupling/heating",
                                            "/coupling/transformation_enthalpy"};
        for (const std::string& d : checkpoint_differences(dir / "one" / "checkpoint.h5", dir / "two" / "checkpoint.h5")) {
            INFO(d);
            CHECK(sums.count(d) == 1);  // (a sum may also come out equal)
        }
        for (const std::string series : {"timeseries.csv", "surface_velocity.csv"}) {
            INFO(series);
            const auto a = csv_numbers(slurp((dir / "one" / series).string()));
            const auto b = csv_numbers(slurp((dir / "two" / series).string()));
            REQUIRE(a.size() == b.size());
            REQUIRE(a.size() > 3);
            for (std::size_t col = 0; col < a[0].size(); ++col) {
                double scale = 0.0;
                for (const auto& r : a) scale = std::max(scale, std::abs(r[col]));
                // (+1e-20: a column that is zero in physics, py, holds rounding noise of ~1e-26 kg m/s; every physical
                // value here is above 1e-9: energies ~1e-3 J, px ~1e-6 kg m/s, times ~1e-8 s)
                for (std::size_t r = 0; r < a.size(); ++r) CHECK(std::abs(a[r][col] - b[r][col]) <= 1e-12 * scale + 1e-20);
            }
        }
    }
}

TEST_CASE("run on 2 ranks refuses what a decomposed simulation does not support yet, naming the deck key", "[cli][mpi]") {
    const std::string relaxed = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/flyer_plate_relaxed.toml";
    const auto r = run_on_ranks(2, "run '" + relaxed + "' --quiet --out '" + scratch("refused").string() + "'");
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(occurrences(r.err, "key 'bond_law.plastic_relaxation': plastic relaxation on a run decomposed over MPI ranks") == 1);
}

TEST_CASE("a checkpoint written on 2 ranks continues on 3 ranks and on one process, to the bit", "[cli][mpi]") {
    // The coarse polycrystal (bonds breaking, near pairs, the mirror wall, the transition): to 0.05 us on 2 ranks, then
    // restarted to 0.1 us on 3 ranks and on one process; every snapshot of both equals the straight 0.1 us run's.
    const std::string poly = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/poly_coarse.toml";
    const std::string cmd = "run '" + poly + "' --set geometry.impact_speed=700m/s --set run.snapshot_interval=25ns "
                            "--threads 1 --quiet";
    const auto dir = scratch("restart_ranks");
    const auto straight = run_shockdem(cmd + " --set run.end_time=0.1us --out '" + (dir / "straight").string() + "'");
    REQUIRE(straight.exit_code == 0);
    const auto half = run_on_ranks(2, cmd + " --set run.end_time=0.05us --out '" + (dir / "half").string() + "'");
    INFO(half.err);
    REQUIRE(half.exit_code == 0);
    for (const auto& [name, ranks] : {std::pair<std::string, int>{"three", 3}, {"one", 1}}) {
        INFO(name);
        std::filesystem::copy(dir / "half", dir / name, std::filesystem::copy_options::recursive);
        const std::string rest = cmd + " --set run.end_time=0.1us --out '" + (dir / name).string() + "' --restart '" +
                                 (dir / name / "checkpoint.h5").string() + "'";
        const auto r = ranks == 1 ? run_shockdem(rest) : run_on_ranks(ranks, rest);
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(same_snapshots(dir / "straight", dir / name) == 5);  // 0, 25, 50 (the restart's start), 75, 100 ns
        CHECK(slurp((dir / name / "particles.xdmf").string()) == slurp((dir / "straight" / "particles.xdmf").string()));
    }
}
