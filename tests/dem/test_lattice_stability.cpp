// Linear stability of the homogeneously strained lattice (dem/lattice_stability.hpp). The limits are compared with
// an independent second implementation (verification/reference/make_reference_table.py: the spec's closed-form
// Option A' law, mpmath, golden-section refinement in q), typed in here so this test needs no file.
#include "dem/lattice_stability.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace shockdem;

namespace {
const dem::BondLaw& study_law() {
    static const dem::BondLaw law =
        dem::make_bond_law(test::law_params(dem::BondLawKind::UniaxialTabulated), test::iron_eos());
    return law;
}
}  // namespace

TEST_CASE("the lattice at rest and in isotropic compression is stable", "[dem][stability]") {
    for (double a : {1.0, 0.8, 0.6, 0.5}) {
        const double f = std::sqrt(a);
        const auto s = dem::homogeneous_lattice_stability(study_law(), 30.0, f, 0.0, 0.0, f, 0.0, 1.0);
        INFO("V/V0 = " << a << ", relative min eigenvalue " << s.relative);
        CHECK(s.stable);
    }
    // At rest the smallest eigenvalue is the zero of the acoustic branch at q = 0 (sampled), to round-off.
    const auto rest = dem::homogeneous_lattice_stability(study_law(), 30.0, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0);
    CHECK(std::abs(rest.relative) < 1e-12);
}

TEST_CASE("uniaxial strain of the study's lattice loses stability where the reference says", "[dem][stability]") {
    const auto m = test::iron_eos();
    // Reference limits (make_reference_table.py, rows stability_limit_*): alpha 0.747619 (3 rows) / 0.754748
    // (bulk); the fully transformed lattice in the alpha width 0.739793 / 0.746350. Tolerance 2e-3 in V/V0: the
    // C++ samples q on a grid (96 per direction here) without refinement, so it finds the onset late, by 1e-3 at
    // most in the bulk (at 400 samples it gives 0.754975 / 0.746557, 2e-4 past the reference's grid-plus-golden
    // search: both sample q); the table differs from the closed form by ~1e-10.
    const dem::StabilityWavevectors three_rows{3.0, 96};
    CHECK(dem::uniaxial_stability_limit(study_law(), m, 30.0, 0.0, 0.55, three_rows) == Approx(0.747619).margin(2e-3));
    CHECK(dem::uniaxial_stability_limit(study_law(), m, 30.0, 0.0, 0.55, {}) == Approx(0.754748).margin(2e-3));
    CHECK(dem::uniaxial_stability_limit(study_law(), m, 30.0, 1.0, 0.55, three_rows) == Approx(0.739793).margin(2e-3));
    CHECK(dem::uniaxial_stability_limit(study_law(), m, 30.0, 1.0, 0.55, {}) == Approx(0.746350).margin(2e-3));
    // Either side of the limit, the two plateaus the flyer plate shows (2900 m/s: V/V0 0.7425; 3000 m/s: 0.7368).
    CHECK(dem::plateau_stability(study_law(), m, 30.0, 0.7425, 1.0, three_rows).stable);
    const auto s = dem::plateau_stability(study_law(), m, 30.0, 0.7368, 1.0, three_rows);
    CHECK_FALSE(s.stable);
    // The unstable wave is a short one with a lateral component (not a long-wave elastic instability).
    CHECK(std::abs(s.qy) > 1.0);
}
