// The AVX-512 bond pass (dem/simd_kernels.hpp) against the scalar pass it replaces (force_pass.hpp pair_pass):
// the same bits for every pair, lane by lane, whatever the case the scalar code has a branch or a select for
// (periodic wrap either way, a box that is not periodic, q below and above the table, one radius or many,
// damping, heat, the strain products, a list whose length is not a multiple of 8, a NaN position); then whole flyer
// impacts run with either kernel and compared bit for bit. On a CPU without AVX-512 the kernel cannot run and the cases say so.
#include "dem/bond_law.hpp"
#include "dem/pair_terms.hpp"
#include "dem/simd_kernels.hpp"
#include "dem/simulation.hpp"
#include "dem/strain.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

using namespace shockdem;

namespace {

struct PairData {
    std::vector<double> x, y, vx, vy, radius, lambda, mass, temperature, damping;
    std::vector<std::uint32_t> I, J;
    std::vector<double> ref_dx, ref_dy;  // reference bond vectors (the strain products)
};

// n elements near a strip of height H, random pairs i < j with separations from 0.5 to 1.6 rest lengths (the
// table's range is about 0.6-1.4 in q: both linear continuations are hit), some across the periodic boundary.
PairData random_pairs(std::size_t n, std::size_t pairs, double d, double H, bool many_radii, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    PairData p;
    for (std::size_t k = 0; k < n; ++k) {
        p.x.push_back(20.0 * d * u(rng));
        p.y.push_back(H * u(rng));
        p.vx.push_back(500.0 * (u(rng) - 0.5));
        p.vy.push_back(500.0 * (u(rng) - 0.5));
        p.radius.push_back(0.5 * d * (many_radii ? 0.9 + 0.2 * u(rng) : 1.0));
        p.lambda.push_back(0.0);
        p.mass.push_back(1e-12);
        p.temperature.push_back(300.0 + 50.0 * u(rng));
    }
    for (std::size_t e = 0; e < pairs; ++e) {
        const std::uint32_t i = static_cast<std::uint32_t>(rng() % (n - 1));
        const std::uint32_t j = i + 1 + static_cast<std::uint32_t>(rng() % (n - 1 - i));
        const double l0 = p.radius[i] + p.radius[j], s = 0.5 + 1.1 * u(rng), a = 6.283185307179586 * u(rng);
        p.x[j] = p.x[i] + s * l0 * std::cos(a);
        double yj = p.y[i] + s * l0 * std::sin(a);
        if (yj >= H) yj -= H;  // stored inside the box: the minimum image wraps it back
        if (yj < 0.0) yj += H;
        p.y[j] = yj;
        p.I.push_back(i);
        p.J.push_back(j);
        p.damping.push_back(1e-3 * (0.5 + u(rng)));
        const double b = 6.283185307179586 * u(rng);
        p.ref_dx.push_back(l0 * std::cos(b));
        p.ref_dy.push_back(l0 * std::sin(b));
    }
    return p;
}

// law != nullptr: the lambda-mixed law (psi(q, mean lambda) as the scalar pass evaluates it).
template <class Damping, class Conduction>
void compare(const PairData& p, const dem::ForceTable& table, double d, double H, bool periodic, bool uniform,
             const dem::UniaxialTabulatedBond* law = nullptr, bool stack = true) {
    std::vector<const double*> nodes;
    const std::size_t np = p.I.size();
    const dem::detail::PairPassState st{p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), p.radius.data(),
                                        p.lambda.data(), p.mass.data(), p.temperature.data(),
                                        periodic ? H : 0.0,
                                        periodic ? 0.5 * H : std::numeric_limits<double>::infinity(), 1e-5};
    const double l0_u = uniform ? d : 0.0, inv_l0sq_u = uniform ? 1.0 / (d * d) : 0.0, G = 0.37;
    std::vector<double> g0(2 * np), pw0(np), hq0(np), g1(2 * np, -7.0), pw1(np, -7.0), hq1(np, -7.0);
    const double* lam = p.lambda.data();
    const auto psi = [&](double q, std::uint32_t i, std::uint32_t j) {
        return law ? law->psi(q, 0.5 * (lam[i] + lam[j])) : table.psi(q);
    };
    Conduction cond;
    if constexpr (Conduction::enabled) cond.conductance_W_K = G;
    dem::detail::pair_pass<false>(np, p.I.data(), p.J.data(), p.damping.data(), Damping{}, cond, l0_u, inv_l0sq_u, psi, st,
                                  {g0.data(), pw0.data(), hq0.data()});
    dem::detail::BondPassArgs a{np, p.I.data(), p.J.data(), p.damping.data(), l0_u, inv_l0sq_u, G,
                                table.view(), st, {g1.data(), pw1.data(), hq1.data()}};
    if (law) {
        a.product = law->product_force().view();
        a.mixed_psi = [](const void* l, double q, double lm) {
            return static_cast<const dem::UniaxialTabulatedBond*>(l)->psi(q, lm);
        };
        a.law = law;
        if (stack) {  // the kernel's own interpolation of the lambda stack, else the law's scalar code per lane
            for (std::size_t k = 0; k <= law->lambda_intervals(); ++k) nodes.push_back(law->lambda_node_force(k).view().c);
            a.stack = {law->lambda_intervals(), nodes.data(), law->lambda_node_force(1).view()};
        }
    }
    dem::detail::bond_pass_avx512<Damping, Conduction>(a);
    CHECK(std::memcmp(g0.data(), g1.data(), sizeof(double) * g0.size()) == 0);
    if (Damping::enabled) CHECK(std::memcmp(pw0.data(), pw1.data(), sizeof(double) * np) == 0);
    if (Conduction::enabled) CHECK(std::memcmp(hq0.data(), hq1.data(), sizeof(double) * np) == 0);
}

// The strain pass (strain.hpp) of pairs [lo, hi) with either kernel: the same products, and nothing written outside.
void compare_strain(const PairData& p, double H, bool periodic, std::size_t lo, std::size_t hi) {
    const std::size_t np = p.I.size();
    std::vector<double> q0(4 * np, -7.0), s0(np, -7.0), q1(4 * np, -7.0), s1(np, -7.0);
    const double L = periodic ? H : 0.0, halfL = periodic ? 0.5 * H : std::numeric_limits<double>::infinity();
    for (std::size_t e = lo; e < hi; ++e) {
        const std::uint32_t i = p.I[e], j = p.J[e];
        const double dx = p.x[j] - p.x[i], dy = dem::min_image_y(p.y[j] - p.y[i], L, halfL);
        dem::strain_products(dx, dy, p.ref_dx[e], p.ref_dy[e], q0.data() + 4 * e, s0.data() + e);
    }
    const dem::detail::StrainPassArgs a{p.I.data(), p.J.data(), p.x.data(), p.y.data(), L, halfL, p.ref_dx.data(),
                                        p.ref_dy.data(), q1.data(), s1.data()};
    dem::detail::strain_pass_avx512(a, lo, hi);
    CHECK(std::memcmp(q0.data(), q1.data(), sizeof(double) * q0.size()) == 0);
    CHECK(std::memcmp(s0.data(), s1.data(), sizeof(double) * s0.size()) == 0);
}

bool kernel_runs() {
    dem::detail::set_simd_enabled(true);
    if (dem::detail::simd_bond_pass_available()) return true;
    WARN("this CPU has no AVX-512: the SIMD bond pass is not used here, nothing to compare");
    return false;
}

} // namespace

TEST_CASE("simd bond pass: the same bits as the scalar pass, pair by pair", "[dem][simd]") {
    if (!kernel_runs()) return;
    const dem::UniaxialTabulatedBond law(test::iron_eos(), test::law_params(dem::BondLawKind::UniaxialTabulated));
    const dem::ForceTable& table = law.parent_force();
    const double d = 9e-6, H = 12.0 * d;
    // Lengths 1..40 cover every tail of a block of 8 and of the kernel's chunk of 256 (600).
    for (std::size_t np : {1u, 3u, 7u, 8u, 9u, 17u, 40u, 600u}) {
        for (int variant = 0; variant < 4; ++variant) {
            const bool many = variant & 1, periodic = variant & 2;
            const PairData p = random_pairs(64, np, d, H, many, 100 + np + static_cast<std::uint64_t>(variant));
            CAPTURE(np, many, periodic);
            compare<dem::NoDamping, dem::NoConduction>(p, table, d, H, periodic, !many);
            compare<dem::CentralDamping, dem::NoConduction>(p, table, d, H, periodic, !many);
            compare<dem::NoDamping, dem::FourierConduction>(p, table, d, H, periodic, !many);
            compare<dem::CentralDamping, dem::FourierConduction>(p, table, d, H, periodic, !many);
        }
    }
    // The strain products: every tail of a block of 8, ranges that start inside the list (the chunks of the pass).
    for (std::size_t np : {1u, 5u, 8u, 13u, 600u})
        for (const bool periodic : {false, true}) {
            const PairData p = random_pairs(64, np, d, H, true, 300 + np);
            CAPTURE(np, periodic);
            compare_strain(p, H, periodic, 0, np);
            if (np > 3) compare_strain(p, H, periodic, 3, np - 1);
        }
    // A NaN position stays NaN in both (the table's low row, no read outside it).
    PairData p = random_pairs(16, 11, d, H, false, 5);
    p.x[p.J[4]] = std::numeric_limits<double>::quiet_NaN();
    compare<dem::CentralDamping, dem::FourierConduction>(p, table, d, H, true, true);
}

TEST_CASE("simd bond pass, lambda-mixed law: the same bits as the scalar pass on every path", "[dem][simd]") {
    if (!kernel_runs()) return;
    const dem::UniaxialTabulatedBond law(test::iron_eos(), test::law_params(dem::BondLawKind::UniaxialTabulated));
    REQUIRE(law.has_product());
    const double d = 9e-6, H = 12.0 * d;
    std::mt19937_64 rng(3);
    for (std::size_t np : {5u, 8u, 41u, 600u}) {
        for (int variant = 0; variant < 2; ++variant) {
            PairData p = random_pairs(64, np, d, H, variant == 1, 7 + np);
            // Elements untransformed, transformed, and between, so pair means hit lam == 0, lam == 1 (and above:
            // 1 + 1 ulp from rounding is the product's table too), and 0 < lam < 1.
            // Between the phases: on a lambda node (weight 0) and anywhere between nodes.
            const double nodes = static_cast<double>(law.lambda_intervals());
            for (double& l : p.lambda) {
                const auto r = rng() % 6;
                l = r == 0   ? 0.0
                    : r == 1 ? 1.0
                    : r == 2 ? std::nextafter(1.0, 2.0)
                    : r == 3 ? 0.37 * static_cast<double>(rng() % 3)
                    : r == 4 ? static_cast<double>(rng() % static_cast<std::uint64_t>(nodes)) / nodes
                             : std::uniform_real_distribution<double>(0.0, 1.0)(rng);
            }
            CAPTURE(np, variant);
            for (const bool stack : {true, false}) {
                CAPTURE(stack);
                compare<dem::NoDamping, dem::NoConduction>(p, law.parent_force(), d, H, true, variant == 0, &law, stack);
                compare<dem::CentralDamping, dem::FourierConduction>(p, law.parent_force(), d, H, true, variant == 0, &law,
                                                                     stack);
            }
        }
    }
}

TEST_CASE("simd bond pass: a flyer impact runs to the same bits with either kernel", "[dem][simd]") {
    if (!kernel_runs()) return;
    auto run = [](bool simd, double damping) {
        dem::detail::set_simd_enabled(simd);
        dem::FlyerPlateParams fp;
        fp.density = 7870.0;
        fp.flyer_length = 40.0 * 9e-6;
        fp.target_length = fp.flyer_length;
        fp.angle_deg = 0.0;  // a bond along x, as the benchmark
        fp.width = 10.0 * 1.7320508075688772 * 9e-6;
        fp.impact_speed = 800.0;
        dem::SimulationParams sp;
        sp.damping_fraction = damping;
        dem::Simulation sim(dem::build_flyer_plate(fp), test::iron_eos(), sp);
        sim.advance(600);  // through the impact: contacts, compression past the table's nodes
        return sim.particles();
    };
    for (double damping : {0.0, 0.1}) {
        CAPTURE(damping);
        const dem::Particles a = run(false, damping), b = run(true, damping);
        REQUIRE(a.size() == b.size());
        CHECK(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * a.size()) == 0);
        CHECK(std::memcmp(a.y.data(), b.y.data(), sizeof(double) * a.size()) == 0);
        CHECK(std::memcmp(a.vx.data(), b.vx.data(), sizeof(double) * a.size()) == 0);
        CHECK(std::memcmp(a.fx.data(), b.fx.data(), sizeof(double) * a.size()) == 0);
        // and the impact did happen: elements near the particle speed up ~ 400 m/s (neither 800 nor 0)
        std::size_t shocked = 0;
        for (std::size_t i = 0; i < a.size(); ++i) shocked += a.vx[i] > 200.0 && a.vx[i] < 600.0;
        CHECK(shocked > a.size() / 10);
    }
    dem::detail::set_simd_enabled(true);
}
