// The stepper: skin independence, restart, conservation, wall, piston, bond breaking, deformation gradient.
#include "core/parallel.hpp"
#include "dem/diagnostics.hpp"
#include "dem/lattice_response.hpp"
#include "dem/pair_terms.hpp"
#include "dem/simulation.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <omp.h>
#include <memory>
#include <random>
#include <string>

using namespace shockdem;

namespace {

constexpr double sqrt3 = 1.7320508075688772;

dem::Configuration small_flyer(double speed = 500.0, std::size_t cols = 60) {
    dem::FlyerPlateParams fp;
    fp.density = 7870.0;
    fp.flyer_length = static_cast<double>(cols) * 0.5 * sqrt3 * 9e-6 + 1e-9;
    fp.target_length = fp.flyer_length;
    fp.impact_speed = speed;
    return dem::build_flyer_plate(fp);
}

} // namespace

TEST_CASE("forces do not depend on the neighbour skin", "[dem][stepper]") {
    dem::SimulationParams a, b;
    a.skin_fraction = a.margin_fraction = 0.05;
    b.skin_fraction = b.margin_fraction = 0.4;
    a.damping_fraction = b.damping_fraction = 0.1;
    dem::Simulation sa(small_flyer(), test::iron_eos(), a), sb(small_flyer(), test::iron_eos(), b);
    sa.advance(400);
    sb.advance(400);
    CHECK(sa.contacts().builds > sb.contacts().builds);
    // Summation order of contact forces may differ; 1e-9 relative to the largest force bounds round-off
    // amplified over 400 steps of a nonlinear lattice.
    double fmax = 0;
    for (double f : sa.particles().fx) fmax = std::max(fmax, std::abs(f));
    REQUIRE(fmax > 0);
    for (std::size_t i = 0; i < sa.particles().size(); ++i) {
        CHECK(std::abs(sa.particles().fx[i] - sb.particles().fx[i]) < 1e-9 * fmax);
        CHECK(std::abs(sa.particles().x[i] - sb.particles().x[i]) < 1e-9 * 9e-6);
    }
}

TEST_CASE("a run restarted from its state is bit-identical", "[dem][stepper][restart]") {
    dem::SimulationParams sp;
    sp.damping_fraction = 0.2;
    dem::Simulation full(small_flyer(), test::iron_eos(), sp);
    full.advance(300);
    dem::Simulation first(small_flyer(), test::iron_eos(), sp);
    first.advance(170);
    test::MemoryCheckpoint ck;
    first.visit_state(ck);
    // A fresh simulation (different initial state) takes over the checkpoint.
    dem::Simulation resumed(small_flyer(100.0), test::iron_eos(), sp);
    ck.reading = true;
    resumed.visit_state(ck);
    resumed.state_restored();
    resumed.advance(130);
    REQUIRE(resumed.step_index() == full.step_index());
    CHECK(resumed.time() == full.time());
    const auto& p = full.particles();
    const auto& q = resumed.particles();
    bool identical = true;
    for (std::size_t i = 0; i < p.size(); ++i)
        identical = identical && p.x[i] == q.x[i] && p.y[i] == q.y[i] && p.vx[i] == q.vx[i] && p.vy[i] == q.vy[i] &&
                    p.fx[i] == q.fx[i] && p.dissipated_energy[i] == q.dissipated_energy[i];
    CHECK(identical);
    CHECK(full.totals().dissipated == resumed.totals().dissipated);
}

TEST_CASE("energy and momentum are conserved in an undamped impact", "[dem][stepper]") {
    dem::Simulation sim(small_flyer(), test::iron_eos(), dem::SimulationParams{});
    const auto t0 = sim.totals();
    sim.advance(400);
    CHECK(sim.totals().potential > 0.3 * t0.kinetic);  // the impact really happened (0.40 measured)
    sim.advance(1600);
    const auto t1 = sim.totals();
    // Velocity Verlet at Courant 0.1: energy error ~3e-5 of the impact energy (dem.energy measures its order).
    CHECK(std::abs(t1.energy() - t0.energy()) < 1e-4 * t0.kinetic);
    // Pair forces are equal and opposite: momentum to round-off (N eps |p|).
    CHECK(std::abs(t1.px - t0.px) < 1e-12 * std::abs(t0.px));
    CHECK(std::abs(t1.py) < 1e-12 * std::abs(t0.px));
}

TEST_CASE("damping dissipates what the energy balance misses", "[dem][stepper]") {
    dem::SimulationParams sp;
    sp.damping_fraction = 0.3;
    dem::Simulation sim(small_flyer(), test::iron_eos(), sp);
    const auto t0 = sim.totals();
    sim.advance(2000);
    const auto t1 = sim.totals();
    CHECK(t1.dissipated > 1e-3 * t0.kinetic);
    // The damping power c v_n^2 uses the half-step velocities the force was evaluated with (the study's Eq. 7
    // bookkeeping), a first-order estimate of the damping work: 0.6 % of the dissipated energy at Courant 0.1
    // (0.28 % at 0.05). 2 % bounds it.
    CHECK(std::abs(t1.energy() - t0.energy()) < 0.02 * t1.dissipated + 1e-4 * t0.kinetic);
    double per_element = 0;
    for (double e : sim.particles().dissipated_energy) per_element += e;
    CHECK(per_element == Approx(t1.dissipated).epsilon(1e-10));
}

TEST_CASE("the mirror wall acts as the element's mirror image", "[dem][wall]") {
    // One element at x from a wall at 0 against an explicit image at -x: same force from the same kernel.
    const auto law = dem::make_bond_law(test::law_params(dem::BondLawKind::UniaxialTabulated), test::iron_eos());
    auto c = dem::empty_configuration(0.0, 100e-6, true, 9e-6, 9e-6, 7870.0);
    const double x = 4.0e-6, r = 4.5e-6;
    c.particles.add(x, 50e-6, -10.0, 0.0, 1e-12, 1e-10, r, 0, 0, 0, 300);
    dem::SimulationParams sp;
    sp.wall.kind = dem::WallKind::Mirror;
    sp.damping_fraction = 0.1;
    dem::Simulation sim(std::move(c), test::iron_eos(), sp);
    const double k0 = 9e-6 * dem::bond_rest_stiffness(law);
    const double c_n = 0.1 * 2 * std::sqrt(k0 * 0.5e-12);  // reduced mass of element and image
    const auto pair = dem::evaluate_pair_with_energy<true>(std::get<dem::UniaxialTabulatedBond>(law), dem::CentralDamping{}, 9e-6,
                                                          -2 * x, 0.0, 20.0, 0.0, 2 * r, 0.0, c_n);
    CHECK(sim.particles().fx[0] == Approx(-pair.f_over_r * (-2 * x)).epsilon(1e-14));
    CHECK(sim.particles().fx[0] > 0);
    // Away from the wall: no force.
    auto c2 = dem::empty_configuration(0.0, 100e-6, true, 9e-6, 9e-6, 7870.0);
    c2.particles.add(5.0e-6, 50e-6, 0.0, 0.0, 1e-12, 1e-10, r, 0, 0, 0, 300);
    dem::Simulation sim2(std::move(c2), test::iron_eos(), sp);
    CHECK(sim2.particles().fx[0] == 0.0);
}

TEST_CASE("a contact with a disc of growing radius tends to the flat-wall limit k0 * overlap", "[dem][wall]") {
    // The contact law depends on s = l / (r_i + r_j): with fixed overlap delta and r_j -> inf, s -> 1 and
    // F = h l0 phi(s) -> h |phi'(1)| delta, a linear spring (the infinite-radius limit of the pair law).
    const auto law = dem::make_bond_law(test::law_params(dem::BondLawKind::UniaxialTabulated), test::iron_eos());
    const auto& ev = std::get<dem::UniaxialTabulatedBond>(law);
    const double h = 9e-6, ri = 4.5e-6, delta = 0.01e-6;
    const double limit = h * dem::bond_rest_stiffness(law) * delta;
    double prev_err = 1e300;
    for (double rj : {1e-5, 1e-4, 1e-3, 1e-2}) {
        const double l0 = ri + rj;
        const auto r = dem::evaluate_pair_with_energy<true>(ev, dem::NoDamping{}, h, l0 - delta, 0.0, 0, 0, l0, 0.0, 0.0);
        const double err = std::abs(r.f_over_r * (l0 - delta) - limit) / limit;
        CHECK(err < prev_err);
        prev_err = err;
    }
    CHECK(prev_err < 1e-5);
}

TEST_CASE("a reflecting wall reverses elements elastically", "[dem][wall]") {
    dem::WallImpactParams wp;
    wp.density = 7870.0;
    wp.length = 200e-6;
    wp.wall_gap = 5e-6;  // just off the wall
    dem::SimulationParams sp;
    sp.wall.kind = dem::WallKind::Reflecting;
    dem::Simulation sim(dem::build_wall_impact(wp), test::iron_eos(), sp);
    const auto t0 = sim.totals();
    sim.advance(1500);
    const auto t1 = sim.totals();
    double xmin = 1;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) xmin = std::min(xmin, sim.particles().x[i] - sim.particles().radius[i]);
    CHECK(xmin >= -1e-12);
    CHECK(t1.px > t0.px);  // the wall pushed back
    // Reflection is exact for a free element; in a compressed lattice each reflection moves an element
    // against its bonds, an O(v dt) energy error per event (the mirror wall has none). 2 % measured; 5 % bound.
    CHECK(std::abs(t1.energy() - t0.energy()) < 0.05 * t0.kinetic);
}

TEST_CASE("a piston drives its body at the prescribed speed and the energy balance closes", "[dem][piston]") {
    auto c = test::strip(80, 3, 30.0);
    for (std::size_t i = 0; i < 6; ++i) c.particles.body[i] = 7;  // first two columns: the piston (bonds kept)
    dem::SimulationParams sp;
    sp.piston = {true, 7, 20.0, 0.0};
    dem::Simulation sim(std::move(c), test::iron_eos(), sp);
    const double K0 = sim.totals().kinetic;  // the piston elements move from the start
    sim.advance(1000);
    const auto t = sim.totals();
    CHECK(sim.particles().vx[0] == 20.0);
    CHECK(sim.particles().x[0] == Approx(0.25 * sqrt3 * 9e-6 + 20.0 * sim.time()).epsilon(1e-9));
    CHECK(t.piston_work > 0);
    // Kinetic + potential gained = piston work (no damping), to the Verlet error (1e-3 bounds ~1e-5 seen).
    CHECK(t.kinetic - K0 + t.potential == Approx(t.piston_work).epsilon(1e-3));
}

TEST_CASE("bonds break beyond the tensile strain and the pair becomes a compression-only contact", "[dem][bonds]") {
    auto c = dem::empty_configuration(0.0, 100e-6, false, 9e-6, 9e-6, 7870.0);
    const double m = 7870.0 * 0.5 * sqrt3 * 81e-12 * 9e-6;
    c.particles.add(0.0, 0.0, -20.0, 0.0, m, 1e-10, 4.5e-6, 0, 0, 0, 300);
    c.particles.add(9e-6, 0.0, 20.0, 0.0, m, 1e-10, 4.5e-6, 0, 0, 1, 300);
    dem::form_bonds(c);
    REQUIRE(c.bonds.size() == 1);
    dem::SimulationParams sp;
    sp.bond_break_strain = 1e-4;
    sp.dt = 1e-10;
    dem::Simulation sim(std::move(c), test::iron_eos(), sp);
    sim.advance(2000);
    CHECK(sim.bonds().size() == 0);
    CHECK(sim.broken_bonds() == 1);
    // Separated, flying apart freely now: no attraction.
    CHECK(sim.particles().x[1] - sim.particles().x[0] > 9e-6 * 1.001);
    CHECK(sim.particles().fx[1] == 0.0);
    CHECK(sim.contacts().size() <= 1);
}

namespace {
// A plate pulled apart by a velocity gradient (vx = 2e7/s x, with a random jitter of 2 % so that its bonds reach a
// break strain at different steps).
dem::Configuration stretched_plate(unsigned seed) {
    dem::FlyerPlateParams fp;
    fp.density = 7870.0;
    fp.flyer_length = 30.0 * 9e-6;
    fp.target_length = 30.0 * 9e-6;
    fp.width = 6.0 * 9e-6;
    fp.impact_speed = 0.0;
    dem::Configuration c = dem::build_flyer_plate(fp);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> jitter(-0.02, 0.02);
    for (std::size_t i = 0; i < c.particles.size(); ++i) c.particles.vx[i] = 2e7 * c.particles.x[i] * (1.0 + jitter(rng));
    return c;
}
} // namespace

TEST_CASE("no bond outlives its break strain: the force pass's gate misses none", "[dem][bonds]") {
    // A stretched plate (stretched_plate): after every step, every bond longer than (1 + strain) l0 must be gone. The stepper skips its
    // scan when the force pass's largest (l / l0)^2 is below the limit (simulation.cpp): a gate that missed a bond
    // would leave one here.
    dem::Configuration c = stretched_plate(3);
    dem::SimulationParams sp;
    sp.bond_break_strain = 0.02;
    dem::Simulation sim(std::move(c), test::iron_eos(), sp);
    // A model that asks for J: the stepper's J (its reference shapes updated for the elements that lost a bond) must be
    // the J a fresh calculation gives from the same bonds.
    struct JRecorder final : dem::ElementModel {
        std::vector<double> J;
        bool wants_volume_ratio() const override { return true; }
        void advance(const dem::StepContext& ctx, dem::Particles&) override { J.assign(ctx.volume_ratio.begin(), ctx.volume_ratio.end()); }
    } recorder;
    sim.set_element_model(&recorder);
    const std::size_t bonds0 = sim.bonds().size();
    const double lim = 1.0 + sp.bond_break_strain;
    std::size_t survivors_past_limit = 0, J_mismatches = 0;
    std::vector<double> J_fresh;
    for (int k = 0; k < 400; ++k) {
        sim.step();
        const auto& b = sim.bonds();
        const auto& p = sim.particles();
        for (std::size_t e = 0; e < b.size(); ++e) {
            if (b.is_dead(static_cast<std::uint32_t>(e))) continue;  // broken, not yet removed (pairs.hpp)
            const double dx = p.x[b.j[e]] - p.x[b.i[e]], dy = sim.box().min_image_dy(p.y[b.j[e]] - p.y[b.i[e]]);
            const double l0 = p.radius[b.i[e]] + p.radius[b.j[e]];
            survivors_past_limit += dx * dx + dy * dy > lim * lim * l0 * l0;
        }
        if (k % 50 == 49) {
            // The model's J of the next step is taken after its drift, from the bonds the step starts with (bonds break
            // at a step's end): the final positions (forces do not move elements) and these bonds. A fresh calculation
            // from them must give the same J as the stepper's, whose shapes were updated break by break.
            const dem::BondList bonds_now = sim.bonds();
            sim.step();
            dem::compute_volume_ratio(sim.particles(), sim.box(), bonds_now, J_fresh);
            REQUIRE(J_fresh.size() == recorder.J.size());
            for (std::size_t i = 0; i < J_fresh.size(); ++i) J_mismatches += J_fresh[i] != recorder.J[i];
        }
    }
    CHECK(survivors_past_limit == 0);
    CHECK(J_mismatches == 0);
    // and bonds did break, over many steps (not all in one)
    CHECK(sim.broken_bonds() > static_cast<std::int64_t>(bonds0 / 10));
    CHECK(sim.bonds().size() > 0);
    sim.set_element_model(nullptr);
}

TEST_CASE("a broken bond left in the list until the next rebuild acts as removed, to the bit", "[dem][bonds]") {
    // Bonds broken in a step stay in the list, dead, until the next contact rebuild removes them (pairs.hpp,
    // BondList::dead); the passes in between (forces, damping power, J, the model-work ledger, the diagnostics' pair
    // sums) must give what the compacted list gives. The same stretched plate with a checkpoint round trip after every
    // step (a checkpoint removes them: every step starts compacted) and stepped without one (dead bonds carried for
    // several steps) must agree bit for bit: positions, velocities, forces, J, the dissipated energy, the model's
    // work, the potential energy and the stresses. The model grows every element's radius a little each step, so the
    // ledger visits every pair, dead ones included.
    const auto build = [] {
        dem::Configuration c = stretched_plate(5);
        dem::SimulationParams sp;
        sp.bond_break_strain = 0.02;
        sp.damping_fraction = 0.1;
        return std::make_unique<dem::Simulation>(std::move(c), test::iron_eos(), sp);
    };
    struct Growing final : dem::ElementModel {
        std::vector<double> J;
        std::size_t most_dead = 0;  // the most dead bonds a step started with
        bool wants_volume_ratio() const override { return true; }
        void advance(const dem::StepContext& ctx, dem::Particles& p) override {
            J.insert(J.end(), ctx.volume_ratio.begin(), ctx.volume_ratio.end());
            most_dead = std::max(most_dead, ctx.bonds.dead.size());
            for (auto& r : p.radius) r *= 1.0 + 1e-5;
        }
    };
    auto one_call = build(), per_step = build();
    Growing m1, m2;
    one_call->set_element_model(&m1);
    per_step->set_element_model(&m2);
    const auto compacted = [](dem::Simulation& sim) {  // what a checkpoint write does first
        sim.visit_state([](const char*, auto&) {});
    };
    for (int k = 0; k < 400; ++k) {
        one_call->advance(1);
        per_step->advance(1);
        compacted(*per_step);
    }
    // The comparison below at a step that ends with dead bonds in the list (the diagnostics must skip them too).
    for (int k = 0; k < 200 && one_call->bonds().dead.empty(); ++k) {
        one_call->advance(1);
        per_step->advance(1);
        compacted(*per_step);
    }
    REQUIRE_FALSE(one_call->bonds().dead.empty());
    // Not vacuous: bonds broke over many steps, dead bonds were carried into later steps, and the contact list was
    // rebuilt while they were (every rebuild removes them first).
    CHECK(one_call->broken_bonds() > 50);
    CHECK(m1.most_dead >= 2);
    CHECK(m2.most_dead == 0);
    CHECK(one_call->contacts().builds > 1);
    CHECK(one_call->broken_bonds() == per_step->broken_bonds());
    CHECK(one_call->bonds().size() - one_call->bonds().dead.size() == per_step->bonds().size());
    const dem::ElementDiagnostics d1 = one_call->element_diagnostics(), d2 = per_step->element_diagnostics();
    CHECK(d1.sxx == d2.sxx);
    CHECK(d1.sxy == d2.sxy);
    CHECK(d1.J == d2.J);
    CHECK(one_call->totals().potential == per_step->totals().potential);
    const auto& a = one_call->particles();
    const auto& b = per_step->particles();
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        differ += a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.vx[i] != b.vx[i] || a.vy[i] != b.vy[i] || a.fx[i] != b.fx[i] ||
                  a.fy[i] != b.fy[i] || a.dissipated_energy[i] != b.dissipated_energy[i];
    CHECK(differ == 0);
    CHECK(m1.J == m2.J);
    CHECK(one_call->totals().model_work == per_step->totals().model_work);
    CHECK(one_call->totals().model_work != 0.0);
    one_call->set_element_model(nullptr);
    per_step->set_element_model(nullptr);
}

TEST_CASE("the least-squares deformation gradient gives J exactly for affine maps and rotations", "[dem][diagnostics]") {
    auto c = test::strip(20, 3, 30.0);
    std::vector<double> J;
    // A rigid rotation about the strip's centre in x (y periodic images move with it only for 180 deg;
    // use a non-periodic copy).
    c.box.periodic_y = false;
    const double th = 0.3, cx = 50e-6, cy = 13e-6;
    dem::BondList bonds;
    for (std::size_t b = 0; b < c.bonds.size(); ++b) {
        const auto i = c.bonds.i[b], j = c.bonds.j[b];
        if (std::abs(c.particles.y[j] - c.particles.y[i]) > 10e-6) continue;  // drop periodic bonds
        bonds.i.push_back(i);
        bonds.j.push_back(j);
        bonds.damping.push_back(0);
        bonds.ref_dx.push_back(c.bonds.ref_dx[b]);
        bonds.ref_dy.push_back(c.bonds.ref_dy[b]);
    }
    auto p = c.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double X = c.particles.x[i] - cx, Y = c.particles.y[i] - cy;
        // rotate, then compress: F = R * diag(0.8, 0.95)
        const double x = 0.8 * X, y = 0.95 * Y;
        p.x[i] = cx + std::cos(th) * x - std::sin(th) * y;
        p.y[i] = cy + std::sin(th) * x + std::cos(th) * y;
    }
    dem::compute_volume_ratio(p, c.box, bonds, J);
    for (std::size_t i = 0; i < p.size(); ++i) CHECK(J[i] == Approx(0.8 * 0.95).epsilon(1e-12));
}

TEST_CASE("J in parallel (each element gathers its bonds) has the serial scatter's bits", "[dem][diagnostics][threads]") {
    // A periodic strip, jittered so every bond differs, with some bonds removed so counts vary.
    auto c = test::strip(40, 12, 30.0);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (std::size_t i = 0; i < c.particles.size(); ++i) {
        c.particles.x[i] = 0.9 * c.particles.x[i] + 9e-6 * u(rng);  // 10 % compression in x, jitter 5 % of d
        c.particles.y[i] += 9e-6 * u(rng);
    }
    dem::BondList bonds;
    for (std::size_t b = 0; b < c.bonds.size(); ++b) {
        if (b % 7 == 3) continue;
        bonds.i.push_back(c.bonds.i[b]);
        bonds.j.push_back(c.bonds.j[b]);
        bonds.damping.push_back(0);
        bonds.ref_dx.push_back(c.bonds.ref_dx[b]);
        bonds.ref_dy.push_back(c.bonds.ref_dy[b]);
    }
    std::vector<double> J1, J2;
    const int saved_threads = omp_get_max_threads();
    const std::size_t saved_min = min_parallel_elements();
    omp_set_num_threads(1);
    dem::VolumeRatioCalculator serial;
    serial.compute(c.particles, c.box, bonds, J1);
    omp_set_num_threads(2);
    set_min_parallel_elements(0);
    dem::VolumeRatioCalculator parallel;
    parallel.compute(c.particles, c.box, bonds, J2);
    parallel.compute(c.particles, c.box, bonds, J2);  // the second call reuses the reference sums
    omp_set_num_threads(saved_threads);
    set_min_parallel_elements(saved_min);
    REQUIRE(J1.size() == c.particles.size());
    REQUIRE(J2.size() == J1.size());
    CHECK(std::memcmp(J1.data(), J2.data(), sizeof(double) * J1.size()) == 0);
    // and J is what the deformation says, not a default: 0.9 within the jitter
    CHECK(J1[J1.size() / 2] == Approx(0.9).margin(0.05));
}

namespace {
// A stand-in for the coming coupling: counts its calls and shrinks every element's radius as Eq. 12 would for
// lambda = 1 (r = r0 (V0e/V0a)^(1/2)), setting lambda = 1.
struct ShrinkModel : dem::ElementModel {
    int calls = 0;
    double last_t = -1;
    double factor = 1.0;
    void advance(const dem::StepContext& ctx, dem::Particles& p) override {
        ++calls;
        last_t = ctx.t;
        for (std::size_t i = 0; i < p.size(); ++i) {
            p.radius[i] = factor * p.radius0[i];
            p.lambda[i] = 1.0;
        }
    }
};
} // namespace

TEST_CASE("an ElementModel runs once per step and its radius change acts through the rest length", "[dem][model]") {
    auto c = test::strip(40, 3, 30.0);
    dem::SimulationParams sp;
    dem::Simulation sim(std::move(c), test::iron_eos(), sp);
    ShrinkModel model;
    model.factor = std::sqrt((1.0 / 8280.0) / (1.0 / 7870.0));  // Eq. 12 at lambda = 1
    sim.set_element_model(&model);
    sim.advance(3);
    CHECK(model.calls == 3);
    CHECK(model.last_t == Approx(2 * sim.dt()));
    // The lattice is now 2.5 % too long for its rest length: bonds pull, the strip contracts in x, and an
    // interior element feels tension (negative stress) in its epsilon bonds.
    const auto d = sim.element_diagnostics();
    const std::size_t mid = test::central_element(sim.particles());
    CHECK(d.sxx[mid] < 0.0);
    // Tension of a lattice stretched by 1/factor along x and y, epsilon law: compare with the lattice sum.
    const auto law = dem::make_bond_law(dem::BondLawParams{}, test::iron_eos());
    const auto ref = dem::homogeneous_lattice_stress(law, 30.0, 1.0 / model.factor, 0, 0, 1.0 / model.factor, 1.0);
    // (The sum's rest length is 1 and its stretch 1/factor, which is the same state in units of the new rest
    // length.) Three steps of motion change the interior strain by ~1e-6 of the 2.5 % stretch: 1e-3 bounds it.
    CHECK(d.sxx[mid] == Approx(ref.sxx).epsilon(1e-3));
}

TEST_CASE("a plate hitting the mirror wall reaches the state of a symmetric impact at twice the speed", "[dem][wall]") {
    // Against a symmetry plane a plate at 500 m/s is stopped; in a flyer impact at 1000 m/s the compressed
    // material moves at 500 m/s: the same state of the same lattice, so the same sigma_xx (Galilean invariance).
    dem::WallImpactParams wp;
    wp.density = 7870.0;
    wp.length = 1500e-6;
    wp.impact_speed = 500.0;
    dem::SimulationParams sp;
    sp.wall.kind = dem::WallKind::Mirror;
    sp.damping_fraction = 0.1;
    dem::Simulation wall(dem::build_wall_impact(wp), test::iron_eos(), sp);
    dem::FlyerPlateParams fp;
    fp.density = 7870.0;
    fp.flyer_length = fp.target_length = 1500e-6;
    fp.impact_speed = 1000.0;
    dem::SimulationParams sf;
    sf.damping_fraction = 0.1;
    dem::Simulation flyer(dem::build_flyer_plate(fp), test::iron_eos(), sf);
    wall.advance(800);
    flyer.advance(800);
    auto mean_sxx = [](const dem::Simulation& s, double x0, double& vx) {
        const auto d = s.element_diagnostics();
        double sum = 0, v = 0;
        int n = 0;
        for (std::size_t i = 0; i < s.particles().size(); ++i)
            if (s.particles().x[i] > x0 + 100e-6 && s.particles().x[i] < x0 + 300e-6) {
                sum += d.sxx[i];
                v += s.particles().vx[i];
                ++n;
            }
        vx = v / n;
        return sum / n;
    };
    double vw = 0, vf = 0;
    const double sw = mean_sxx(wall, 0.0, vw), sfl = mean_sxx(flyer, 1500e-6, vf);
    CHECK(sw > 15e9);  // ~20.7 GPa: a real shock state
    CHECK(std::abs(vw) < 1.0);
    CHECK(vf == Approx(500.0).epsilon(0.01));
    // Same plateau, averaged over ~90 elements 100-300 um behind the interface; 1 % covers the ringing
    // (measured agreement 4 digits).
    CHECK(sw == Approx(sfl).epsilon(0.01));
}

TEST_CASE("memory by structure: every per-element structure counted, the ledger only with a model", "[dem][memory]") {
    dem::Simulation sim(small_flyer(), test::iron_eos(), dem::SimulationParams{});
    const std::size_t n = sim.particles().size();
    const auto bytes_of = [&](const std::string& prefix) {
        for (const auto& q : sim.memory_use())
            if (std::string(q.name).rfind(prefix, 0) == 0) return q.bytes;
        FAIL("no structure named " << prefix);
        return std::size_t{0};
    };
    // 17 doubles and three ids per element (particles.hpp), at least; each bond's i, j, damping and reference vector.
    CHECK(bytes_of("particles") >= n * (17 * sizeof(double) + 16));
    CHECK(bytes_of("bonds") >= sim.bonds().size() * 32);
    CHECK(bytes_of("force pass") >= sim.bonds().size() * 2 * sizeof(double));
    // Without an element model nothing changes the pair energies: no ledger arrays (issue 21: 17 B per element).
    CHECK(bytes_of("model-work ledger") == 0);
    ShrinkModel m;
    sim.set_element_model(&m);
    CHECK(bytes_of("model-work ledger") >= n * (2 * sizeof(double) + 1));
    sim.set_element_model(nullptr);
    CHECK(bytes_of("model-work ledger") == 0);
}
