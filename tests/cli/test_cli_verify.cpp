// shockdem verify: the table's columns, selection, exit codes, and the --report files.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <filesystem>

using shockdem::test::run_shockdem;
using shockdem::test::slurp;

TEST_CASE("verify --format csv has the documented header and PASS/REPORT rows", "[cli][verify]") {
    const auto r = run_shockdem("verify --only thermo --format csv");
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.rfind("id,quantity,measured,reference,tolerance,tolerance_kind,unit,verdict,note\n", 0) == 0);
    CHECK_THAT(r.out, Catch::Contains("thermo.reference_enthalpy/study_value,"));
    CHECK_THAT(r.out, Catch::Contains(",PASS,"));
    CHECK_THAT(r.out, Catch::Contains(",REPORT,"));
    CHECK_THAT(r.out, !Catch::Contains(",FAIL,"));
    CHECK_THAT(r.err, Catch::Contains("0 FAIL"));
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
    const auto table = slurp((dir / "tables" / "thermo_boundary.csv").string());
    CHECK(table.rfind("T_K,p_GPa\n200,", 0) == 0);
    std::filesystem::remove_all(dir);
}
