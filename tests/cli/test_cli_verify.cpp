// shockdem verify: the table's columns, selection, exit codes, and the --report files.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>
#include <sstream>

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
