// Threads inside one simulation (issue 11): the kinetics engine and the coupling step their element blocks in
// parallel (OpenMP), and account_model_work sums fixed chunks of the pair lists. Every per-element array, statistic
// and ledger sum must be the same bits for any thread count, so each case runs the same problem with
// omp_set_num_threads(1) and (2) and compares with memcmp; the failure a parallel loop meets must be the one the
// serial loop meets (lowest failing element).
#include "../thermo/iron_data.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "dem/simd_kernels.hpp"
#include "io/deck.hpp"
#include "kinetics/kinetics_engine.hpp"
#include "run/build_simulation.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <omp.h>
#include <span>
#include <string>
#include <vector>

using namespace shockdem;

namespace {

const std::string kFlyer = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/flyer_plate.toml";

template <class T>
bool same_bits(std::span<const T> a, std::span<const T> b) {
    return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
    return same_bits(std::span<const T>(a), std::span<const T>(b));
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Sets the OpenMP thread count and lets loops of any size go parallel (core/parallel.hpp: the small cases here
// would otherwise run on one thread whatever the count); both restored on scope exit.
struct ThreadCount {
    int saved = omp_get_max_threads();
    std::size_t saved_min = min_parallel_elements();
    explicit ThreadCount(int n) {
        omp_set_num_threads(n);
        set_min_parallel_elements(0);
    }
    ~ThreadCount() {
        omp_set_num_threads(saved);
        set_min_parallel_elements(saved_min);
    }
};

// What a coupled run leaves: every per-element array of the particles and the engine, the ledgers and statistics.
struct CoupledState {
    dem::Particles p;
    std::vector<double> engine_dT, T_end;
    std::vector<kinetics::Branch> branch;
    coupling::TransitionLedger ledger;
    kinetics::KineticsStats stats;
    dem::Totals totals;
};

// The study's flyer plate cut to 1440 elements (6 engine blocks), 1000 m/s, 600 steps (0.12 us: the shock and the
// transformation front are in the target), with restart points every 150 steps (the CVODE history drop).
CoupledState run_flyer(int threads, const std::string& branch_steps) {
    const ThreadCount tc(threads);
    const io::Deck deck = io::load_deck(kFlyer, {"geometry.flyer_length=1400um", "geometry.target_length=2400um",
                                                 "run.checkpoint_every=150", "transition.branch_steps=" + branch_steps});
    run::BuiltSimulation b = run::build_simulation(deck);
    REQUIRE(b.coupling);
    REQUIRE(b.coupling->engine().block_count() >= 4);
    b.sim->advance(600);
    CoupledState s;
    s.p = b.sim->particles();
    const auto& e = b.coupling->engine();
    s.engine_dT.assign(e.dT_irr().begin(), e.dT_irr().end());
    s.T_end.assign(e.temperature_at_end().begin(), e.temperature_at_end().end());
    s.branch.assign(e.branch().begin(), e.branch().end());
    s.ledger = b.coupling->ledger();
    s.stats = e.totals();
    s.totals = b.sim->totals();
    return s;
}

void require_same(const CoupledState& a, const CoupledState& b) {
    for (auto f : {&dem::Particles::x, &dem::Particles::y, &dem::Particles::vx, &dem::Particles::vy, &dem::Particles::fx,
                   &dem::Particles::fy, &dem::Particles::radius, &dem::Particles::lambda, &dem::Particles::temperature,
                   &dem::Particles::pressure, &dem::Particles::dissipated_power, &dem::Particles::dissipated_energy,
                   &dem::Particles::heat_power})
        CHECK(same_bits(a.p.*f, b.p.*f));
    CHECK(same_bits(a.engine_dT, b.engine_dT));
    CHECK(same_bits(a.T_end, b.T_end));
    CHECK(same_bits(a.branch, b.branch));
    CHECK(same_bits(a.ledger.transformation_enthalpy_J, b.ledger.transformation_enthalpy_J));
    CHECK(same_bits(a.ledger.heat_conducted_J, b.ledger.heat_conducted_J));
    CHECK(same_bits(a.ledger.heat_conducted_net_J, b.ledger.heat_conducted_net_J));
    CHECK(same_bits(a.ledger.heating_J, b.ledger.heating_J));
    CHECK(same_bits(a.totals.model_work, b.totals.model_work));
    CHECK(same_bits(a.totals.potential, b.totals.potential));
    CHECK(same_bits(a.totals.kinetic, b.totals.kinetic));
    CHECK(a.stats.integrated == b.stats.integrated);
    CHECK(a.stats.skipped == b.stats.skipped);
    CHECK(a.stats.closed_form == b.stats.closed_form);
    CHECK(a.stats.exact == b.stats.exact);
    CHECK(a.stats.exact_events == b.stats.exact_events);
    CHECK(a.stats.band_solves == b.stats.band_solves);
    CHECK(a.stats.internal_steps == b.stats.internal_steps);
    CHECK(a.stats.reinits == b.stats.reinits);
    CHECK(a.stats.root_events == b.stats.root_events);
}

} // namespace

TEST_CASE("coupled flyer plate: every per-element array and ledger sum the same bits on 1 and 2 threads",
          "[coupling][threads]") {
    const CoupledState one = run_flyer(1, "exact"), two = run_flyer(2, "exact");
    // The run did transform and heat, so the comparison covers the closed-form, exact and Newton paths.
    REQUIRE(one.stats.exact > 0);
    REQUIRE(one.stats.closed_form > 0);
    REQUIRE(one.ledger.transformation_enthalpy_J != 0.0);
    REQUIRE(one.totals.model_work != 0.0);
    require_same(one, two);
}

TEST_CASE("coupled flyer plate: the AVX-512 kernels (lambda-mixed bond pass, batched mixture Newton) give the scalar code's bits",
          "[coupling][simd]") {
    dem::detail::set_simd_enabled(true);
    if (!dem::detail::simd_bond_pass_available()) {
        WARN("this CPU has no AVX-512: nothing to compare");
        return;
    }
    const CoupledState simd = run_flyer(1, "exact");
    dem::detail::set_simd_enabled(false);
    const CoupledState scalar = run_flyer(1, "exact");
    dem::detail::set_simd_enabled(true);
    // Pairs on the parent's table and between the phases (0.12 us is too early for a fully transformed element:
    // the product's table is covered pair by pair in tests/dem/test_simd_kernels.cpp).
    std::size_t parent = 0, between = 0;
    for (const double l : simd.p.lambda) (l == 0.0 ? parent : between) += l < 1.0;
    CHECK(parent > 0);
    CHECK(between > 0);
    require_same(simd, scalar);
}

TEST_CASE("coupled flyer plate through CVODE (per-block solver pools): the same bits on 1 and 2 threads",
          "[coupling][threads]") {
    const CoupledState one = run_flyer(1, "cvode"), two = run_flyer(2, "cvode");
    REQUIRE(one.stats.integrated > 0);
    REQUIRE(one.stats.reinits > 0);
    require_same(one, two);
}

TEST_CASE("kinetics engine: a failure inside the parallel loop is the lowest failing element's, on any thread count",
          "[kinetics][threads]") {
    const std::size_t n = 3 * kinetics::KineticsEngine::kBlockElements + 17;
    const std::vector<double> d(n, 9e-6);
    std::vector<double> p0(n, 14e9), p1(n, 14e9), q(n, 1e8);
    // Elements in the third and the second block get a non-finite pressure: the second block's is reported.
    p1[2 * kinetics::KineticsEngine::kBlockElements + 5] = std::numeric_limits<double>::quiet_NaN();
    p1[kinetics::KineticsEngine::kBlockElements + 40] = std::numeric_limits<double>::infinity();
    std::string messages[2];
    for (int t = 1; t <= 2; ++t) {
        const ThreadCount tc(t);
        kinetics::KineticsEngine e({test::table1_iron(), thermo::KineticsOrder::First, 300.0}, d);
        std::vector<double> lambda(n, e.initial_lambda());
        try {
            e.advance(0.2e-9, {p0, p1, q}, lambda);
            FAIL("no failure");
        } catch (const SolverError& err) {
            messages[t - 1] = err.what();
        }
    }
    CHECK(messages[0].find("element " + std::to_string(kinetics::KineticsEngine::kBlockElements + 40) + " ") !=
          std::string::npos);
    CHECK(messages[0] == messages[1]);
}
