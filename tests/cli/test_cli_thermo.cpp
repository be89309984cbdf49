// The thermo subcommands print what their help says, in both formats.
#include "run_cli.hpp"

#include <catch2/catch.hpp>
#include <sstream>

using shockdem::test::run_shockdem;

namespace {
std::vector<std::string> lines(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream ss(s);
    for (std::string l; std::getline(ss, l);) out.push_back(l);
    return out;
}
} // namespace

TEST_CASE("thermo threshold --dG 13.40 --T 300 --format csv prints p_GPa", "[cli][thermo]") {
    const auto r = run_shockdem("thermo threshold --dG 13.40 --T 300 --format csv");
    REQUIRE(r.exit_code == 0);
    const auto l = lines(r.out);
    REQUIRE(l.size() == 2);
    CHECK(l[0] == "p_GPa");
    // Eqs. 8-10 with Table 1 (H0 derived from 11.15 GPa): 13.0577 GPa (independent Python evaluation).
    CHECK(std::stod(l[1]) == Approx(13.0577).margin(1e-3));
    CHECK_THAT(r.err, Catch::Contains("H0(epsilon)"));  // the derived value is printed, on stderr for CSV
}

TEST_CASE("thermo threshold along an isentrope and the energy mode", "[cli][thermo]") {
    auto r = run_shockdem("thermo threshold --dG 13.40 --isentrope alpha --format csv");
    REQUIRE(r.exit_code == 0);
    CHECK(std::stod(lines(r.out)[1]) == Approx(12.946).margin(1e-3));
    r = run_shockdem("thermo threshold --dG=-8.24 --T 300 --format csv");
    REQUIRE(r.exit_code == 0);
    CHECK(std::stod(lines(r.out)[1]) == Approx(9.9676).margin(1e-3));
    r = run_shockdem("thermo threshold --p 13.37 --T 300 --format csv");
    REQUIRE(r.exit_code == 0);
    CHECK(lines(r.out)[0] == "dG_J_g");
    CHECK(std::stod(lines(r.out)[1]) == Approx(15.605).margin(1e-2));
}

TEST_CASE("thermo boundary prints T_K,p_GPa rows", "[cli][thermo]") {
    const auto r = run_shockdem("thermo boundary --T-from 200 --T-to 400 --T-step 100 --format csv");
    REQUIRE(r.exit_code == 0);
    const auto l = lines(r.out);
    REQUIRE(l.size() == 4);
    CHECK(l[0] == "T_K,p_GPa");
    CHECK(l[2].rfind("300,", 0) == 0);
    CHECK(std::stod(l[2].substr(4)) == Approx(11.15).margin(1e-6));
}

TEST_CASE("thermo point prints both phases with dG", "[cli][thermo]") {
    const auto r = run_shockdem("thermo point --p 0 --T 300 --format csv");
    REQUIRE(r.exit_code == 0);
    const auto l = lines(r.out);
    REQUIRE(l.size() == 3);
    CHECK(l[0] == "phase,p_GPa,T_K,V_cm3_g,H_J_g,S_J_gK,G_J_g,Tr_K,dG_J_g");
    CHECK(l[1].rfind("alpha,0,300,0.1270648,79.3,0.489,", 0) == 0);  // V0 = 1/7.87 cm^3/g; H0, S0 of Table 1
}

TEST_CASE("human format is an aligned table with a rule", "[cli][thermo]") {
    const auto r = run_shockdem("thermo boundary --T-from 300 --T-to 300 --T-step 1");
    REQUIRE(r.exit_code == 0);
    CHECK_THAT(r.out, Catch::Contains("T_K  p_GPa"));
    CHECK_THAT(r.out, Catch::Contains("---"));
}
