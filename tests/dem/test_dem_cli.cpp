// The mechanics commands from the outside: export-lammps-table writes a parsable LAMMPS table whose force
// column matches the bond law, bench mechanics prints its row, bad options exit 2 with one line.
#include "../cli/run_cli.hpp"
#include "dem/bond_law.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace shockdem;

TEST_CASE("export-lammps-table writes N/R lines and SI force = h d phi(r/d)", "[dem][cli]") {
    const std::string file = "test_dem_cli_alpha.table";
    const auto r = test::run_shockdem("export-lammps-table --phase alpha --units si --points 101 --out " + file);
    REQUIRE(r.exit_code == 0);
    std::ifstream in(file);
    std::string line, keyword;
    bool header = false;
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') continue;
        if (line == "SHOCKDEM_alpha") { keyword = line; continue; }
        if (line.rfind("N 101 R ", 0) == 0) { header = true; continue; }
        std::istringstream ss(line);
        std::vector<double> v(4);
        ss >> v[0] >> v[1] >> v[2] >> v[3];
        rows.push_back(v);
    }
    CHECK(keyword == "SHOCKDEM_alpha");
    CHECK(header);
    REQUIRE(rows.size() == 101);
    const auto law = dem::make_bond_law(dem::BondLawParams{}, {test::alpha_cold(), std::nullopt});
    const double d = 9e-6, h = 9e-6;
    for (const auto& v : {rows[0], rows[50], rows[100]}) {
        const double s = v[1] / d;
        // 12 significant digits printed
        CHECK(v[3] == Approx(h * d * dem::bond_value(law, s, 0.0).phi).epsilon(1e-10).margin(1e-12));
        CHECK(v[2] == Approx(h * d * d * dem::bond_energy(law, s, 0.0)).epsilon(1e-10).margin(1e-20));
    }
    std::remove(file.c_str());
    const auto bad = test::run_shockdem("export-lammps-table --phase alpha --units lj --out x.table");
    CHECK(bad.exit_code == 2);
    CHECK(bad.err.find("--units") != std::string::npos);
}

TEST_CASE("bench mechanics prints one row whose numbers add up and whose energy is conserved", "[dem][cli]") {
    const auto r = test::run_shockdem("bench mechanics --n 1000 --steps 20 --format csv");
    REQUIRE(r.exit_code == 0);
    std::istringstream out(r.out);
    std::string header, row;
    std::getline(out, header);
    std::getline(out, row);
    CHECK(header == "N,nx,ny,steps,threads,setup_s,loop_s,particle_steps_per_s,ns_per_particle_step,contact_builds,"
                    "rel_energy_error,kernel,bytes_per_element,peak_rss_MiB,ranks,ghosts_per_rank_max,state_digest");
    std::vector<std::string> cells_text;
    std::istringstream cells(row);
    for (std::string c; std::getline(cells, c, ',');) cells_text.push_back(c);
    REQUIRE(cells_text.size() == 17);
    // One process: no ghosts; the digest 16 hex digits (tests/cli/test_cli_mpi.cpp compares it across rank counts).
    CHECK(cells_text[14] == "1");
    CHECK(cells_text[15] == "0");
    CHECK(cells_text[16].size() == 16);
    // The heap per element: at least the particles' 17 doubles and 3 ids and three bonds' 32 B each (dem/particles.hpp,
    // dem/pairs.hpp); the process's peak at least that heap.
    const double bytes_per_element = std::stod(cells_text[12]), peak_MiB = std::stod(cells_text[13]);
    CHECK(bytes_per_element >= 17 * 8 + 16 + 3 * 32 * 0.9);
    CHECK(peak_MiB * 1048576.0 >= bytes_per_element * 1000 * 0.97);
    CHECK((cells_text[11] == "avx512" || cells_text[11] == "scalar"));
    std::vector<double> v;
    for (std::size_t k = 0; k < 11; ++k) v.push_back(std::stod(cells_text[k]));
    const double N = v[0], steps = v[3], threads = v[4], loop_s = v[6], rate = v[7], ns_per = v[8], rel_energy = v[10];
    CHECK(threads >= 1);
    // The lattice is whole columns and rows, so N is the nearest fit to --n: within one column (3 % here).
    CHECK(N == Approx(1000).epsilon(0.03));
    CHECK(steps == 20);
    // rate = N steps / loop time, and ns per particle-step its inverse, to the 5 printed digits.
    CHECK(rate == Approx(N * steps / loop_s).epsilon(1e-3));
    CHECK(ns_per == Approx(1e9 / rate).epsilon(1e-3));
    // Damping off by default: velocity Verlet at Courant 0.1 keeps |dE|/E below 1e-3 of the impact energy (the
    // a-priori bound of dem.energy: (omega_max dt)^2 / 8 of the stiffest modes' share).
    CHECK(std::abs(rel_energy) < 1e-3);
    const auto bad = test::run_shockdem("bench mechanics --n 10");
    CHECK(bad.exit_code == 2);
    const auto bad_kernel = test::run_shockdem("bench mechanics --n 1000 --kernel sse9");
    CHECK(bad_kernel.exit_code == 2);
    CHECK(bad_kernel.err.find("--kernel") != std::string::npos);
}
