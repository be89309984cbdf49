// The energy ledger's table (dem/pair_energy_table.hpp) against the bond law's own energy and force, which it
// replaces in Simulation::account_model_work: on the grid, between lambda nodes, and for the quantity the ledger
// forms, the change of a pair's energy when its rest length and lambda move by one step's worth at fixed positions.
#include "dem/pair_energy_table.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>
#include <algorithm>
#include <cmath>
#include <random>

using namespace shockdem;

namespace {

template <class Law>
void check_law(const Law& law) {
    const dem::PairEnergyTable table(dem::BondLaw{law});
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> s_of(0.8, 1.2), lam_of(0.0, 1.0), step(-1.0, 1.0);
    double worst_e = 0.0, worst_f = 0.0, worst_diff = 0.0;
    for (int k = 0; k < 20000; ++k) {
        const double s = s_of(rng);
        // A quarter on the pure phases and the stack's nodes, where the law has its own code paths.
        double lam = lam_of(rng);
        if (k % 4 == 1) lam = k % 8 == 1 ? 0.0 : 1.0;
        if (k % 4 == 2) lam = std::floor(lam * 32.0) / 32.0;
        const double q = s * s;
        double e = 0.0, f = 0.0;
        table.evaluate(law, q, lam, e, f);
        const double exact = law.energy(s, lam);
        worst_e = std::max(worst_e, std::abs(e - exact));
        worst_f = std::max(worst_f, std::abs(f - law.psi(q, lam)) / std::max(std::abs(law.psi(q, lam)), 1e9));
        // One step of a transforming pair: l0 by ~1e-4 relative (dlambda ~ 0.02), so s the other way.
        const double lam1 = std::clamp(lam + 0.02 * step(rng), 0.0, 1.0);
        const double s1 = s * (1.0 + 1e-4 * step(rng));
        double e1 = 0.0, f1 = 0.0;
        table.evaluate(law, s1 * s1, lam1, e1, f1);
        const double d_exact = law.energy(s1, lam1) - exact;
        worst_diff = std::max(worst_diff, std::abs((e1 - e) - d_exact) / std::max(std::abs(d_exact), 1e3));
    }
    // Energy: the Hermite bound is ~0.3 Pa at s = 0.8 (pair_energy_table.hpp), Phi there ~5e9 Pa; 3 Pa leaves room
    // for the interpolation in lambda (the law's own rule, applied to both).
    CHECK(worst_e < 3.0);
    // Force: ~1e-11 relative by the bound; 1e-10 is the law's own force-table accuracy (bond_law.hpp).
    CHECK(worst_f < 1e-10);
    // The ledger's quantity: per-step energy changes of 1e3-1e7 Pa to better than 1e-5 relative (the ledger's
    // closure tolerances are 1e-3 and wider).
    CHECK(worst_diff < 1e-5);
    // Off the grid the law itself answers.
    double e = 0.0, f = 0.0;
    table.evaluate(law, 0.2, 0.3, e, f);
    CHECK(e == law.energy(std::sqrt(0.2), 0.3));
    CHECK(f == law.psi(0.2, 0.3));
}

} // namespace

TEST_CASE("pair energy table: Option A' (uniaxial tabulated) law's energy and force", "[dem][ledger]") {
    check_law(dem::UniaxialTabulatedBond(test::iron_eos(), test::law_params(dem::BondLawKind::UniaxialTabulated)));
}

TEST_CASE("pair energy table: Option A (hydrostatic Murnaghan) law's energy and force", "[dem][ledger]") {
    check_law(dem::HydrostaticMurnaghanBond(test::iron_eos(), test::law_params(dem::BondLawKind::HydrostaticMurnaghan)));
}
