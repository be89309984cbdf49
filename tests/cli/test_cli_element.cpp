// `shockdem element`: malformed pressure histories exit 2 with one line; a good one prints the table.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <fstream>

using shockdem::test::count_lines;
using shockdem::test::expect_input_error;
using shockdem::test::run_shockdem;

namespace {
std::string write_file(const std::string& name, const std::string& text) {
    const std::string path = "/tmp/shockdem_test_element_" + name;
    std::ofstream(path) << text;
    return path;
}
} // namespace

TEST_CASE("element rejects empty, non-monotone and unit-less histories", "[cli][element][errors]") {
    expect_input_error("element --p-history ''", "empty pressure history");
    expect_input_error("element --p-history ' '", "empty pressure history");
    expect_input_error("element --p-history 0:0", "at least two points");
    expect_input_error("element --p-history 0:0,10:5,5:6", "non-monotone time");
    expect_input_error("element --p-history 0:0,0:5", "non-monotone time");
    expect_input_error("element --p-history 0:0,,10:5", "point 2 is empty");
    expect_input_error("element --p-history 0:0:1,10:5", "not of the form t:p");
    expect_input_error("element --p-history '0 GPa:0,10:5'", "is a pressure, but a time is expected");
    expect_input_error("element --p-history '0:0,10:5 furlongs'", "unknown unit");
    expect_input_error("element --p-history nosuchfile.csv", "neither a readable file nor a t_ns:p_GPa list");
    expect_input_error("element --p-history 0:0,10:-50", "pressures must exceed");
    expect_input_error("element --p-history 0:0,10:20 --order 3", "--order");
    expect_input_error("element --p-history 0:0,10:20 --diameter 0", "--diameter");
}

TEST_CASE("element rejects CSV histories without units or points", "[cli][element][errors]") {
    const auto no_units = write_file("no_units.csv", "t,p\n0,0\n10,20\n");
    expect_input_error("element --p-history " + no_units, no_units + ":1: missing units");
    const auto empty = write_file("empty.csv", "# nothing here\n\n");
    expect_input_error("element --p-history " + empty, "empty pressure history file");
    const auto header_only = write_file("header_only.csv", "t_ns,p_GPa\n");
    expect_input_error("element --p-history " + header_only, "empty pressure history");
    const auto back = write_file("back.csv", "t [ns],p [GPa]\n0,0\n10,5\n9,6\n");
    expect_input_error("element --p-history " + back, "non-monotone time");
    const auto text = write_file("text.csv", "t_ns,p_GPa\n0,zero\n");
    expect_input_error("element --p-history " + text, text + ":2:");
}

TEST_CASE("element integrates a good history (inline and CSV, any column order and units)", "[cli][element]") {
    const auto r = run_shockdem("element --p-history 0:0,100:20 --format csv");
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.rfind("t_ns,p_GPa,T_K,dG_J_g,lambda,branch\n", 0) == 0);
    CHECK(count_lines(r.out) == 1002);  // header + start + 1000 steps
    CHECK_THAT(r.out, Catch::Contains(",forward\n"));
    CHECK_THAT(r.out, Catch::Contains(",reverse\n"));
    CHECK_THAT(r.out, Catch::Contains(",frozen\n"));
    CHECK_THAT(r.err, Catch::Contains("# kinetics:"));
    // The same history as a CSV file with pressure first in kbar and time in us.
    const auto f = write_file("good.csv", "\"p (kbar)\",\"t [us]\"\n0,0\n200,0.1\n");
    const auto c = run_shockdem("element --p-history " + f + " --format csv");
    REQUIRE(c.exit_code == 0);
    CHECK(c.out == r.out);
}
