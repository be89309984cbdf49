// The thermal-pressure forces (dem/thermal_pressure_forces.hpp): virial p I in homogeneous deformations, work
// conjugacy with the element volumes, momentum, thread-count invariance; in the stepper: off by default, the
// diagnostics' stress, the energy ledger with W_th.
#include "core/parallel.hpp"
#include "dem/simulation.hpp"
#include "dem/thermal_pressure_forces.hpp"
#include "dem_test_material.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <omp.h>
#include <random>
#include <vector>

using namespace shockdem;

namespace {

constexpr double kP = 3e9;  // [Pa] the thermal pressure of the tests
constexpr double kD = 9e-6; // [m] element diameter of test::strip

// The thermal forces alone (fx, fy zeroed first) and their virial at p's positions; J and the sums from one compute().
struct ThermalPass {
    dem::VolumeRatioCalculator calc;
    dem::ThermalPressureForces forces;
    std::vector<double> J, wxx, wyy, wxy;
    ThermalPass() { calc.keep_element_sums(true); }
    void evaluate(dem::Particles& p, const dem::Box& box, const dem::BondList& bonds, double h) {
        calc.compute(p, box, bonds, J);
        std::fill(p.fx.begin(), p.fx.end(), 0.0);
        std::fill(p.fy.begin(), p.fy.end(), 0.0);
        forces.add_forces(calc, h, box, bonds, p);
        wxx.assign(p.size(), 0.0);
        wyy.assign(p.size(), 0.0);
        wxy.assign(p.size(), 0.0);
        forces.add_virial(calc, h, box, bonds, p, wxx, wyy, wxy);
    }
};

// A strip through the Simulation, so its bonds are sorted (i < j, by i) and indexed as the stepper has them.
dem::Simulation strip_simulation(std::size_t cols, std::size_t rows, const dem::SimulationParams& sp = {}) {
    return dem::Simulation(test::strip(cols, rows, 30.0), test::iron_eos(), sp);
}

// Elements with six bonds whose neighbours all have six: their neighbourhood is the perfect lattice.
std::vector<bool> deep_interior(const dem::BondList& b, std::size_t n) {
    std::vector<int> count(n, 0);
    for (std::size_t e = 0; e < b.size(); ++e) {
        ++count[b.i[e]];
        ++count[b.j[e]];
    }
    std::vector<bool> deep(n);
    for (std::size_t k = 0; k < n; ++k) deep[k] = count[k] == 6;
    for (std::size_t e = 0; e < b.size(); ++e)
        if (count[b.i[e]] != 6 || count[b.j[e]] != 6) deep[b.i[e]] = deep[b.j[e]] = false;
    return deep;
}

// An element model that applies a constant thermal pressure and heats nothing.
struct ConstantThermalPressure final : dem::ElementModel {
    double p_th = kP;
    bool apply = true;
    int calls = 0;
    std::vector<double> work;  // StepContext::thermal_work of the last step
    bool wants_volume_ratio() const override { return true; }
    bool applies_thermal_pressure() const override { return apply; }
    void advance(const dem::StepContext& ctx, dem::Particles& p) override {
        ++calls;
        std::fill(p.thermal_pressure.begin(), p.thermal_pressure.end(), p_th);
        work.assign(ctx.thermal_work.begin(), ctx.thermal_work.end());
    }
};

} // namespace

TEST_CASE("thermal-pressure forces: in a homogeneous deformation the virial is p_th I and interior forces vanish",
          "[dem][thermal_pressure]") {
    // A perfect triangular lattice, periodic in y, deformed by F (F12 = 0 keeps the y period: the image (0, Ly) maps
    // to (0, F22 Ly)); isotropic, uniaxial and a shear with volume change. The virial identity
    // sum_b (M dX_b) (x) dx_b = p V0 J A^-T A^T = p V I holds exactly, so the only error is round-off of ~10 terms
    // of size p V: 1e-12 relative (measured ~1e-15). The net force is sum_b (M_i + M_j) dX_b = 2 M sum_b dX_b = 0 up
    // to the cancellation of 12 terms of size p V0 / d: 1e-12 of that scale.
    struct Case {
        const char* name;
        double F11, F21, F22;
    };
    const Case cases[] = {{"isotropic", 0.9, 0.0, 0.9}, {"uniaxial", 0.8, 0.0, 1.0}, {"sheared", 0.85, 0.2, 0.95}};
    dem::Simulation sim = strip_simulation(16, 12);
    const double h = sim.thickness();
    const std::vector<bool> deep = deep_interior(sim.bonds(), sim.particles().size());
    for (const Case& c : cases) {
        SECTION(c.name) {
            dem::Particles p = sim.particles();
            dem::Box box = sim.box();
            for (std::size_t i = 0; i < p.size(); ++i) {
                const double X = p.x[i], Y = p.y[i];
                p.x[i] = c.F11 * X;
                p.y[i] = c.F21 * X + c.F22 * Y;
            }
            box.y_lo *= c.F22;
            box.y_hi *= c.F22;
            std::fill(p.thermal_pressure.begin(), p.thermal_pressure.end(), kP);
            ThermalPass t;
            t.evaluate(p, box, sim.bonds(), h);
            std::size_t checked = 0;
            for (std::size_t k = 0; k < p.size(); ++k) {
                if (!deep[k]) continue;
                ++checked;
                REQUIRE(t.calc.element_form()[k] == dem::StrainShape::Form::Affine);
                const double V = p.cell_area[k] * h * t.J[k];
                CHECK(t.J[k] == Approx(c.F11 * c.F22).epsilon(1e-12));
                CHECK(t.wxx[k] / V == Approx(kP).epsilon(1e-12));
                CHECK(t.wyy[k] / V == Approx(kP).epsilon(1e-12));
                CHECK(std::abs(t.wxy[k] / V) < 1e-12 * kP);
                const double scale = kP * p.cell_area[k] * h / kD;
                CHECK(std::abs(p.fx[k]) < 1e-12 * scale);
                CHECK(std::abs(p.fy[k]) < 1e-12 * scale);
            }
            CHECK(checked > 100);
        }
    }
}

namespace {

// A disordered patch: the strip compressed 10 % in x and jittered by 5 % of d, with every seventh bond removed (so
// bond counts vary) and a non-uniform thermal pressure p_th (1 +- 0.5) 3 GPa.
struct Patch {
    dem::Particles p;
    dem::Box box;
    dem::BondList bonds;
    double h = 0.0;
};

Patch disordered_patch() {
    dem::Simulation sim = strip_simulation(24, 12);
    Patch s{sim.particles(), sim.box(), {}, sim.thickness()};
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < s.p.size(); ++i) {
        s.p.x[i] = 0.9 * s.p.x[i] + 0.05 * kD * u(rng);
        s.p.y[i] += 0.05 * kD * u(rng);
        s.p.thermal_pressure[i] = kP * (1.0 + 0.5 * u(rng));
    }
    const dem::BondList& b = sim.bonds();
    for (std::size_t e = 0; e < b.size(); ++e) {
        if (e % 7 == 3) continue;
        s.bonds.i.push_back(b.i[e]);
        s.bonds.j.push_back(b.j[e]);
        s.bonds.damping.push_back(0.0);
        s.bonds.ref_dx.push_back(b.ref_dx[e]);
        s.bonds.ref_dy.push_back(b.ref_dy[e]);
    }
    s.bonds.index.build(s.bonds.i, s.bonds.j, s.p.size());
    return s;
}

// A star whose centre's J is the non-affine mean(s^2): three bonds at 0, 120, 240 deg rotated to 0, 60, 100 deg with
// their lengths kept (det A / det B ~ 0.6 of mean s^2). The three outer elements have one bond each: J = 1 fixed.
Patch nonaffine_star() {
    Patch s;
    s.box.periodic_y = false;
    s.h = kD;
    const double area = 0.5 * std::sqrt(3.0) * kD * kD;
    s.p.add(0.0, 0.0, 0, 0, 1.0, area, 0.5 * kD, 0, 0, 0, 300.0);
    const double pi = 3.141592653589793;
    const double ref_deg[] = {0.0, 120.0, 240.0}, cur_deg[] = {0.0, 60.0, 100.0};
    for (int k = 0; k < 3; ++k) {
        const double a = cur_deg[k] * pi / 180.0, a0 = ref_deg[k] * pi / 180.0;
        s.p.add(kD * std::cos(a), kD * std::sin(a), 0, 0, 1.0, area, 0.5 * kD, 0, 0, k + 1, 300.0);
        s.bonds.i.push_back(0);
        s.bonds.j.push_back(static_cast<std::uint32_t>(k + 1));
        s.bonds.damping.push_back(0.0);
        s.bonds.ref_dx.push_back(kD * std::cos(a0));
        s.bonds.ref_dy.push_back(kD * std::sin(a0));
    }
    for (std::size_t i = 0; i < s.p.size(); ++i) s.p.thermal_pressure[i] = kP * (1.0 + 0.1 * static_cast<double>(i));
    s.bonds.index.build(s.bonds.i, s.bonds.j, s.p.size());
    return s;
}

// sum f . delta - sum_i p_i (V_i(x + delta) - V_i(x)) for delta = eps * dir, and sum p dV itself.
struct Residual {
    double residual, work;
};
Residual conjugacy_residual(const Patch& s, const std::vector<double>& dir_x, const std::vector<double>& dir_y, double eps) {
    dem::Particles p = s.p;
    ThermalPass at_x;
    at_x.evaluate(p, s.box, s.bonds, s.h);
    const std::vector<dem::StrainShape::Form> form_x = at_x.calc.element_form();
    dem::Particles q = p;
    for (std::size_t i = 0; i < q.size(); ++i) {
        q.x[i] += eps * dir_x[i];
        q.y[i] += eps * dir_y[i];
    }
    ThermalPass at_q;
    at_q.evaluate(q, s.box, s.bonds, s.h);
    REQUIRE(at_q.calc.element_form() == form_x);  // J is one smooth function over the displacement
    double fdx = 0.0, pdV = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        fdx += p.fx[i] * eps * dir_x[i] + p.fy[i] * eps * dir_y[i];
        pdV += p.thermal_pressure[i] * p.cell_area[i] * s.h * (at_q.J[i] - at_x.J[i]);
    }
    return {fdx - pdV, pdV};
}

void check_conjugacy(const Patch& s) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::vector<double> dx(s.p.size()), dy(s.p.size());
    for (std::size_t i = 0; i < s.p.size(); ++i) {
        dx[i] = kD * u(rng);
        dy[i] = kD * u(rng);
    }
    // f is the exact gradient of sum p V at x, so the residual is the second-order term of sum p V's Taylor series:
    // halving delta quarters it. eps = 1e-4 .. 2.5e-5 of d: the second-order term (~eps^2 p V) stays far above the
    // round-off of the work (~1e-16 p V), and the forms do not change. Ratio within 10 % of 4 (measured ~4.00).
    const Residual r1 = conjugacy_residual(s, dx, dy, 1e-4), r2 = conjugacy_residual(s, dx, dy, 0.5e-4),
                   r3 = conjugacy_residual(s, dx, dy, 0.25e-4);
    INFO("work " << r1.work << " J, residuals " << r1.residual << ", " << r2.residual << ", " << r3.residual << " J");
    REQUIRE(std::abs(r1.work) > 0.0);
    // The residual is a small part of the work (O(eps) of it up to cancellation among the random terms: 4e-3 measured
    // on the star, 1e-5 on the patch); the ratios are the sharp test: a first-order mismatch would make them 2.
    CHECK(std::abs(r1.residual) < 1e-2 * std::abs(r1.work));
    CHECK(r1.residual / r2.residual == Approx(4.0).epsilon(0.1));
    CHECK(r2.residual / r3.residual == Approx(4.0).epsilon(0.1));
}

} // namespace

TEST_CASE("thermal-pressure forces are work conjugate to the element volumes, to second order",
          "[dem][thermal_pressure]") {
    SECTION("a disordered patch (affine J), non-uniform p_th") {
        const Patch s = disordered_patch();
        ThermalPass t;
        dem::Particles p = s.p;
        t.evaluate(p, s.box, s.bonds, s.h);
        std::size_t affine = 0;
        for (const auto f : t.calc.element_form()) affine += f == dem::StrainShape::Form::Affine;
        CHECK(affine > p.size() * 9 / 10);
        check_conjugacy(s);
    }
    SECTION("a non-affine element (J = mean s^2) among elements with fixed J = 1") {
        const Patch s = nonaffine_star();
        ThermalPass t;
        dem::Particles p = s.p;
        t.evaluate(p, s.box, s.bonds, s.h);
        REQUIRE(t.calc.element_form()[0] == dem::StrainShape::Form::NonAffine);
        REQUIRE(t.calc.element_form()[1] == dem::StrainShape::Form::Fixed);
        check_conjugacy(s);
    }
}

TEST_CASE("thermal-pressure forces conserve momentum", "[dem][thermal_pressure]") {
    // Equal and opposite per bond; the element sums round differently, so zero to N eps of sum |f| (1e-12).
    const Patch s = disordered_patch();
    dem::Particles p = s.p;
    ThermalPass t;
    t.evaluate(p, s.box, s.bonds, s.h);
    double sx = 0.0, sy = 0.0, mag = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        sx += p.fx[i];
        sy += p.fy[i];
        mag += std::abs(p.fx[i]) + std::abs(p.fy[i]);
    }
    REQUIRE(mag > 0.0);
    CHECK(std::abs(sx) < 1e-12 * mag);
    CHECK(std::abs(sy) < 1e-12 * mag);
}

TEST_CASE("thermal-pressure forces have the same bits for 1 and 2 threads", "[dem][thermal_pressure][threads]") {
    const Patch s = disordered_patch();
    const int saved_threads = omp_get_max_threads();
    const std::size_t saved_min = min_parallel_elements();
    dem::Particles p1 = s.p, p2 = s.p;
    omp_set_num_threads(1);
    ThermalPass serial;
    serial.evaluate(p1, s.box, s.bonds, s.h);
    omp_set_num_threads(2);
    set_min_parallel_elements(0);
    ThermalPass parallel;
    parallel.evaluate(p2, s.box, s.bonds, s.h);
    omp_set_num_threads(saved_threads);
    set_min_parallel_elements(saved_min);
    CHECK(std::memcmp(p1.fx.data(), p2.fx.data(), sizeof(double) * p1.size()) == 0);
    CHECK(std::memcmp(p1.fy.data(), p2.fy.data(), sizeof(double) * p1.size()) == 0);
    double mag = 0.0;
    for (const double f : p1.fx) mag += std::abs(f);
    CHECK(mag > 0.0);  // and they are forces, not zeros
}

TEST_CASE("stepper: without applies_thermal_pressure() the thermal pressure is not applied", "[dem][thermal_pressure]") {
    // A model that sets p_th = 3 GPa but does not apply it: the run has the bits of a run without thermal pressure
    // (p_th left at 0); applying it changes them (so the comparison can fail).
    const auto run = [](bool set_pressure, bool apply) {
        dem::Simulation sim = strip_simulation(20, 6);
        for (std::size_t i = 0; i < sim.particles().size(); ++i) sim.particles().vx[i] = 10.0 * std::sin(0.37 * i);
        ConstantThermalPressure m;
        m.p_th = set_pressure ? kP : 0.0;
        m.apply = apply;
        sim.set_element_model(&m);
        sim.advance(50);
        sim.set_element_model(nullptr);
        return sim.particles();
    };
    const dem::Particles base = run(false, false), off = run(true, false), on = run(true, true);
    const auto same = [](const dem::Particles& a, const dem::Particles& b) {
        return std::memcmp(a.x.data(), b.x.data(), sizeof(double) * a.size()) == 0 &&
               std::memcmp(a.vx.data(), b.vx.data(), sizeof(double) * a.size()) == 0 &&
               std::memcmp(a.fx.data(), b.fx.data(), sizeof(double) * a.size()) == 0 &&
               std::memcmp(a.fy.data(), b.fy.data(), sizeof(double) * a.size()) == 0;
    };
    CHECK(same(base, off));
    CHECK_FALSE(same(base, on));
}

TEST_CASE("stepper: the diagnostics' stress and pressure of a lattice at rest are the thermal pressure", "[dem][thermal_pressure]") {
    // At rest length the pair forces vanish, so sigma_xx = sigma_yy = p_th from the thermal virial alone (round-off:
    // 1e-12); without the model the stress is 0. The element pressure is the cold curve at J = 1 (0) plus p_th, so
    // sigma_xx - p (the Hugoniot's deviator column) is 0, not p_th (the diagnostics once left p_th out of p).
    dem::Simulation sim = strip_simulation(20, 6);
    ConstantThermalPressure m;
    std::fill(sim.particles().thermal_pressure.begin(), sim.particles().thermal_pressure.end(), kP);
    const std::size_t mid = test::central_element(sim.particles());
    CHECK(std::abs(sim.element_diagnostics().sxx[mid]) < 1e-6 * kP);
    sim.set_element_model(&m);
    sim.refresh();
    const auto d = sim.element_diagnostics();
    CHECK(d.sxx[mid] == Approx(kP).epsilon(1e-12));
    CHECK(d.syy[mid] == Approx(kP).epsilon(1e-12));
    CHECK(std::abs(d.sxy[mid]) < 1e-12 * kP);
    CHECK(d.pressure[mid] == Approx(kP).epsilon(1e-12));
    CHECK(std::abs(d.sxx[mid] - d.pressure[mid]) < 1e-12 * kP);
    sim.set_element_model(nullptr);
    CHECK(std::abs(sim.element_diagnostics().pressure[mid]) < 1e-6 * kP);  // no model: the cold curve at J = 1
}

TEST_CASE("stepper: thermal-pressure runs have the same bits for 1 and 2 threads", "[dem][thermal_pressure][threads]") {
    const auto run = [](int threads) {
        const int saved_threads = omp_get_max_threads();
        const std::size_t saved_min = min_parallel_elements();
        omp_set_num_threads(threads);
        set_min_parallel_elements(0);
        dem::Simulation sim = strip_simulation(20, 6);
        for (std::size_t i = 0; i < sim.particles().size(); ++i) sim.particles().vy[i] = 10.0 * std::cos(0.71 * i);
        ConstantThermalPressure m;
        sim.set_element_model(&m);
        sim.advance(40);
        sim.set_element_model(nullptr);
        omp_set_num_threads(saved_threads);
        set_min_parallel_elements(saved_min);
        return std::make_pair(sim.particles(), sim.totals().thermal_work);
    };
    const auto [a, wa] = run(1);
    const auto [b, wb] = run(2);
    CHECK(std::memcmp(a.x.data(), b.x.data(), sizeof(double) * a.size()) == 0);
    CHECK(std::memcmp(a.fx.data(), b.fx.data(), sizeof(double) * a.size()) == 0);
    CHECK(std::memcmp(a.fy.data(), b.fy.data(), sizeof(double) * a.size()) == 0);
    CHECK(wa == wb);
    CHECK(wa != 0.0);
}

TEST_CASE("stepper: K + U + D - W - W_th closes to the Verlet error with a constant thermal pressure",
          "[dem][thermal_pressure][energy]") {
    // A periodic strip with random velocities and p_th = 3 GPa from t = 0 (set before refresh(), so the first forces
    // have it): the free x surfaces expand and the lattice rings. With p_th constant, W_th = sum p dV telescopes, so
    // the only error is velocity Verlet's, O(dt^2): halving dt quarters the largest deviation (within 3 .. 5).
    const auto max_error = [](double courant, double& thermal_work, double& kinetic) {
        dem::SimulationParams sp;
        sp.courant = courant;
        dem::Simulation sim = strip_simulation(20, 6, sp);
        std::mt19937_64 rng(23);
        std::normal_distribution<double> v(0.0, 20.0);
        for (std::size_t i = 0; i < sim.particles().size(); ++i) {
            sim.particles().vx[i] = v(rng);
            sim.particles().vy[i] = v(rng);
        }
        std::fill(sim.particles().thermal_pressure.begin(), sim.particles().thermal_pressure.end(), kP);
        ConstantThermalPressure m;
        sim.set_element_model(&m);
        sim.refresh();
        const double e0 = sim.totals().energy();
        const double t_end = 20.0 * kD / sim.wave_speed();  // ~4 wave transits of the strip
        double err = 0.0;
        kinetic = 0.0;
        while (sim.time() < t_end * (1.0 - 1e-9)) {
            sim.advance(std::max<std::int64_t>(1, static_cast<std::int64_t>(0.05 * t_end / sim.dt())));
            const auto t = sim.totals();
            err = std::max(err, std::abs(t.energy() - e0));
            kinetic = std::max(kinetic, t.kinetic);
        }
        thermal_work = sim.totals().thermal_work;
        sim.set_element_model(nullptr);
        return err;
    };
    double w1 = 0.0, w2 = 0.0, k1 = 0.0, k2 = 0.0;
    const double e1 = max_error(0.2, w1, k1), e2 = max_error(0.1, w2, k2);
    // The thermal forces did work (the plate expanded), far more than the error: without W_th the ledger would not close.
    CHECK(w1 > 1e3 * e1);
    CHECK(w2 == Approx(w1).epsilon(0.05));
    CHECK(e1 < 1e-2 * k1);  // Verlet at courant 0.2 (twice the default) on a ringing strip: ~1e-3 of K (measured)
    CHECK(e1 / e2 == Approx(4.0).margin(1.0));
}

TEST_CASE("stepper: a thermal-pressure run restarted from its state is bit-identical", "[dem][thermal_pressure][restart]") {
    // Bonds break on the way (the pressure pushes the free surfaces out): the J the next step's thermal work starts from
    // is that of the positions and bonds a restart has, so nothing but visit_state() is needed.
    dem::SimulationParams sp;
    sp.bond_break_strain = 0.007;
    sp.damping_fraction = 0.1;
    const auto make = [&](ConstantThermalPressure& m) {
        dem::Simulation sim = strip_simulation(20, 6, sp);
        std::fill(sim.particles().thermal_pressure.begin(), sim.particles().thermal_pressure.end(), kP);
        sim.set_element_model(&m);
        sim.refresh();
        return sim;
    };
    ConstantThermalPressure m_full, m_first, m_resumed;
    dem::Simulation full = make(m_full);
    full.advance(300);
    dem::Simulation first = make(m_first);
    first.advance(40);
    test::MemoryCheckpoint ck;
    first.visit_state(ck);
    dem::Simulation resumed = make(m_resumed);
    resumed.advance(7);  // another state, overwritten by the checkpoint
    ck.reading = true;
    resumed.visit_state(ck);
    resumed.state_restored();
    resumed.advance(260);
    CHECK(full.broken_bonds() > first.broken_bonds());  // bonds broke after the checkpoint too
    CHECK(first.broken_bonds() > 0);
    const auto& p = full.particles();
    const auto& q = resumed.particles();
    CHECK(std::memcmp(p.x.data(), q.x.data(), sizeof(double) * p.size()) == 0);
    CHECK(std::memcmp(p.vx.data(), q.vx.data(), sizeof(double) * p.size()) == 0);
    CHECK(std::memcmp(p.fx.data(), q.fx.data(), sizeof(double) * p.size()) == 0);
    CHECK(full.totals().thermal_work == resumed.totals().thermal_work);
    CHECK(full.totals().thermal_work != 0.0);
    full.set_element_model(nullptr);
    first.set_element_model(nullptr);
    resumed.set_element_model(nullptr);
}
