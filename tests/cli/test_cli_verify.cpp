// shockdem verify: the table's columns, selection, exit codes, and the --report files.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using shockdem::test::run_shockdem;
using shockdem::test::slurp;

TEST_CASE("verify --format csv has the documented header and PASS/REPORT rows", "[cli][verify]") {
    const auto r = run_shockdem("verify --only thermo --format csv");
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.rfind("id,quantity,measured,reference,tolerance,tolerance_kind,unit,verdict,basis,note\n", 0) == 0);
    CHECK_THAT(r.out, Catch::Contains("thermo.reference_enthalpy/independent,"));
    CHECK_THAT(r.out, Catch::Contains(",PASS,independent,"));
    CHECK_THAT(r.out, Catch::Contains(",PASS,consistency,"));
    CHECK_THAT(r.out, Catch::Contains(",REPORT,study,"));
    CHECK_THAT(r.out, !Catch::Contains(",FAIL,"));
    CHECK_THAT(r.err, Catch::Contains("validation PASS (analytic "));
    CHECK_THAT(r.err, Catch::Contains("0 FAIL"));
}

// Every row's verdict and basis go together: REPORT <=> study, and PASS rows name a reference basis.
TEST_CASE("verify: every row has a basis, REPORT rows are exactly the study rows", "[cli][verify]") {
    const auto r = run_shockdem("verify --only thermo,kinetics.ramp,dem.anisotropy,shock.transition_predictions --format csv");
    REQUIRE(r.exit_code == 0);
    std::stringstream ss(r.out);
    std::string line;
    std::getline(ss, line);  // header
    int rows = 0;
    const std::string bases[] = {"analytic", "independent", "conservation", "convergence", "experiment", "consistency"};
    while (std::getline(ss, line)) {
        INFO(line);
        const bool report = line.find(",REPORT,study,") != std::string::npos;
        bool validated = false;
        for (const auto& b : bases) validated = validated || line.find(",PASS," + b + ",") != std::string::npos;
        CHECK((report || validated));
        ++rows;
    }
    CHECK(rows > 40);
}

// A user's clone without the experimental data (or with an unreadable file) must not pass silently.
TEST_CASE("verify: missing experimental data is a FAIL row and a non-zero exit", "[cli][verify]") {
    const auto empty = std::filesystem::temp_directory_path() / "shockdem_test_no_data";
    std::filesystem::remove_all(empty);
    std::filesystem::create_directories(empty);
    ::setenv("SHOCKDEM_DATA_DIR", empty.c_str(), 1);
    const auto r = run_shockdem("verify --only shock.validation --quick --format csv");
    ::unsetenv("SHOCKDEM_DATA_DIR");
    std::filesystem::remove_all(empty);
    CHECK(r.exit_code == 1);
    CHECK_THAT(r.out, Catch::Contains("shock.validation/experiments/data,"));
    CHECK_THAT(r.out, Catch::Contains("iron_hugoniot_experiments.csv: cannot open"));
    CHECK_THAT(r.out, Catch::Contains(",FAIL,experiment,"));
}

TEST_CASE("verify --only with no match is an input error", "[cli][verify]") {
    const auto r = run_shockdem("verify --only no-such-case");
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::Contains("no verification case id contains 'no-such-case'"));
}

TEST_CASE("verify --report writes CSV, JSON, tables, figures and report.md", "[cli][verify]") {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "shockdem_test_report";
    std::filesystem::remove_all(dir);
    const auto r = run_shockdem("verify --only thermo.boundary_table --report " + dir.string());
    REQUIRE(r.exit_code == 0);
    CHECK(std::filesystem::exists(dir / "results.csv"));
    CHECK(std::filesystem::exists(dir / "results.json"));
    CHECK(std::filesystem::exists(dir / "tables" / "thermo_boundary.csv"));
    CHECK(std::filesystem::exists(dir / "figures" / "thermo_boundary.png"));  // drawn by scripts/plot_report.py
    const auto md = slurp((dir / "report.md").string());
    CHECK_THAT(md, Catch::Contains("![alpha/epsilon phase boundary](figures/thermo_boundary.png)"));
    // Rows grouped by basis: the boundary table has independent and consistency rows.
    CHECK_THAT(md, Catch::Contains("### independent ("));
    CHECK_THAT(md, Catch::Contains("### consistency ("));
    CHECK_THAT(slurp((dir / "results.json").string()), Catch::Contains("\"basis\": \"independent\""));
    const auto table = slurp((dir / "tables" / "thermo_boundary.csv").string());
    CHECK(table.rfind("T_K,p_GPa\n200,", 0) == 0);
    std::filesystem::remove_all(dir);
}

namespace {

// The stderr lines of the suite's progress (verify/suite_progress.hpp), and the other stderr lines.
struct ProgressLines {
    std::vector<std::string> progress, other;
};
ProgressLines split_stderr(const std::string& err) {
    ProgressLines p;
    std::stringstream ss(err);
    std::string line;
    while (std::getline(ss, line)) (line.rfind("verify [", 0) == 0 ? p.progress : p.other).push_back(line);
    return p;
}

} // namespace

TEST_CASE("verify: a progress line per case on stderr, --quiet silences them, stdout keeps only the table",
          "[cli][verify]") {
    const auto r = run_shockdem("verify --only thermo --format csv");
    REQUIRE(r.exit_code == 0);
    // The cases run: the ids before '/' in the CSV rows.
    std::set<std::string> cases;
    std::stringstream rows(r.out);
    std::string row;
    std::getline(rows, row);  // header
    while (std::getline(rows, row)) cases.insert(row.substr(0, row.find('/')));
    const std::string n = std::to_string(cases.size());
    REQUIRE(cases.size() > 5);
    // None of the thermo cases is long enough for a start line: one line each when it finishes.
    const auto lines = split_stderr(r.err);
    REQUIRE(lines.progress.size() == cases.size());
    const std::regex format("verify \\[ ?\\d+/" + n +
                            R"(\] +\d+:\d\d elapsed, ETA +\d+:\d\d  thermo\.[a-zA-Z0-9_]+ done in \d+\.\d s)");
    for (const auto& l : lines.progress) CHECK(std::regex_match(l, format));
    CHECK(lines.progress.back().rfind("verify [" + n + "/" + n + "]", 0) == 0);
    CHECK(r.out.find("verify [") == std::string::npos);
    const auto quiet = run_shockdem("verify --only thermo --format csv --quiet");
    REQUIRE(quiet.exit_code == 0);
    CHECK(split_stderr(quiet.err).progress.empty());
    CHECK(quiet.out == r.out);
    CHECK(split_stderr(quiet.err).other == lines.other);  // the summary line (csv mode), nothing else
}

// Cases that share cached runs (the quick 1000 m/s coupled plate is asked for by all three transition cases) and
// cheap ones, run at once: the table is the serial one, byte for byte.
TEST_CASE("verify --jobs 2 prints the same table as --jobs 1", "[cli][verify]") {
    const std::string only =
        "--only thermo.boundary,kinetics.ramp,transition.wave_count,transition.two_jump,transition.jump_conditions --quick";
    const auto serial = run_shockdem("verify " + only + " --jobs 1 --quiet");
    const auto parallel = run_shockdem("verify " + only + " --jobs 2 --quiet");
    REQUIRE(serial.exit_code == 0);
    CHECK(parallel.exit_code == 0);
    CHECK(parallel.out == serial.out);
    CHECK_THAT(serial.out, Catch::Contains("transition.two_jump/"));
}

TEST_CASE("verify --jobs takes a whole number of threads", "[cli][verify]") {
    for (const std::string bad : {"0", "-1", "2.5", "x"}) {
        const auto r = run_shockdem("verify --only thermo --jobs " + bad);
        CHECK(r.exit_code == 2);
        CHECK_THAT(r.err, Catch::Contains("--jobs: '" + bad + "' is not a number of threads"));
        CHECK(r.out.empty());
    }
}
