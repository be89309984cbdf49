// The results a run hands back survive the cereal archive that carries them between MPI ranks (run/result_archive.hpp,
// run/distributed_runs.hpp) field by field: every field set to a value of its own, written, read back, compared.
#include "run/result_archive.hpp"

#include <catch2/catch.hpp>

#include <cereal/archives/binary.hpp>

#include <sstream>

using namespace shockdem;

namespace {

template <class T>
T round_trip(const T& in) {
    std::ostringstream os(std::ios::binary);
    {
        cereal::BinaryOutputArchive ar(os);
        T copy = in;
        ar(copy);
    }
    std::istringstream is(os.str(), std::ios::binary);
    cereal::BinaryInputArchive ar(is);
    T out;
    ar(out);
    return out;
}

// A wave state whose every field differs from the others and from its default (k shifts them all).
analysis::WaveState wave(double k) {
    analysis::WaveState w;
    w.us_m_s = 1 + k, w.up_m_s = 2 + k, w.sigma_xx_Pa = 3 + k, w.v_over_v0 = 4 + k, w.pressure_Pa = 5 + k;
    w.deviator_Pa = 6 + k, w.lambda = 7 + k, w.temperature_K = 8 + k;
    w.fit = {9 + k, 10 + k, 11 + k, 12};
    return w;
}

void check_wave(const analysis::WaveState& a, const analysis::WaveState& b) {
    CHECK(a.us_m_s == b.us_m_s);
    CHECK(a.up_m_s == b.up_m_s);
    CHECK(a.sigma_xx_Pa == b.sigma_xx_Pa);
    CHECK(a.v_over_v0 == b.v_over_v0);
    CHECK(a.pressure_Pa == b.pressure_Pa);
    CHECK(a.deviator_Pa == b.deviator_Pa);
    CHECK(a.lambda == b.lambda);
    CHECK(a.temperature_K == b.temperature_K);
    CHECK(a.fit.speed == b.fit.speed);
    CHECK(a.fit.intercept == b.fit.intercept);
    CHECK(a.fit.rms_residual == b.fit.rms_residual);
    CHECK(a.fit.points == b.fit.points);
}

} // namespace

TEST_CASE("a shock measurement, profile and surface record survive the archive", "[run][archive]") {
    analysis::ShockMeasurement m;
    m.waves = {wave(0), wave(100)};
    m.final_state = wave(200);
    m.snapshots_used = 7, m.snapshots_past_far_face = 2, m.t_first_s = 1e-8, m.t_last_s = 2e-7;
    m.note = "a note", m.refused = "refused because";
    const auto r = round_trip(m);
    REQUIRE(r.waves.size() == 2);
    check_wave(r.waves[0], m.waves[0]);
    check_wave(r.waves[1], m.waves[1]);
    check_wave(r.final_state, m.final_state);
    CHECK(r.snapshots_used == 7);
    CHECK(r.snapshots_past_far_face == 2);
    CHECK(r.t_first_s == 1e-8);
    CHECK(r.t_last_s == 2e-7);
    CHECK(r.note == m.note);
    CHECK(r.refused == m.refused);

    analysis::Profile p;
    p.time_s = 3e-7;
    p.x_m = {1, 2}, p.count = {3, 4}, p.up_m_s = {5, 6}, p.sigma_xx_Pa = {7, 8}, p.density_kg_m3 = {9, 10};
    p.pressure_Pa = {11, 12}, p.lambda = {13, 14}, p.temperature_K = {15, 16};
    const auto q = round_trip(p);
    CHECK(q.time_s == p.time_s);
    CHECK(q.x_m == p.x_m);
    CHECK(q.count == p.count);
    CHECK(q.up_m_s == p.up_m_s);
    CHECK(q.sigma_xx_Pa == p.sigma_xx_Pa);
    CHECK(q.density_kg_m3 == p.density_kg_m3);
    CHECK(q.pressure_Pa == p.pressure_Pa);
    CHECK(q.lambda == p.lambda);
    CHECK(q.temperature_K == p.temperature_K);

    const auto s = round_trip(analysis::FreeSurfaceSample{1.5e-7, 650.25, 3.2e-3});
    CHECK(s.t_s == 1.5e-7);
    CHECK(s.u_m_s == 650.25);
    CHECK(s.x_m == 3.2e-3);
}

TEST_CASE("a ramp result survives the archive", "[run][archive]") {
    run::RampResult r;
    r.strain_rate_per_s = 1e7, r.elements = 276, r.analysed = 102, r.steps = 755, r.dt_s = 1.9e-10, r.heating_W_kg = 6e13;
    r.samples = {{1, 2, 3, 4, 5, 6, 7}, {8, 9, 10, 11, 12, 13, 14}};
    r.first_growth = run::RampCrossing{1, 2, 3, 4, 5};
    r.onset = run::RampCrossing{6, 7, 8, 9, 10};
    r.element_half = run::RampCrossing{11, 12, 13, 14, 15};  // half and element_onset stay empty
    r.stopped_at_stress = true;
    const auto q = round_trip(r);
    CHECK(q.strain_rate_per_s == 1e7);
    CHECK(q.elements == 276);
    CHECK(q.analysed == 102);
    CHECK(q.steps == 755);
    CHECK(q.dt_s == 1.9e-10);
    CHECK(q.heating_W_kg == 6e13);
    REQUIRE(q.samples.size() == 2);
    CHECK(q.samples[1].t_s == 8);
    CHECK(q.samples[1].strain == 9);
    CHECK(q.samples[1].sigma_xx_Pa == 10);
    CHECK(q.samples[1].p_Pa == 11);
    CHECK(q.samples[1].T_K == 12);
    CHECK(q.samples[1].lambda == 13);
    CHECK(q.samples[1].p_kinetics_Pa == 14);
    REQUIRE(q.first_growth);
    CHECK(q.first_growth->t_s == 1);
    CHECK(q.first_growth->p_kinetics_Pa == 5);
    REQUIRE(q.onset);
    CHECK(q.onset->sigma_xx_Pa == 7);
    CHECK(q.onset->p_Pa == 8);
    CHECK(q.onset->T_K == 9);
    CHECK_FALSE(q.half);
    CHECK_FALSE(q.element_onset);
    REQUIRE(q.element_half);
    CHECK(q.element_half->t_s == 11);
    CHECK(q.stopped_at_stress);
}
