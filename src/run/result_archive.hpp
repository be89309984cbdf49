#pragma once
// cereal serialisation of the analysis results a run hands back (run/distributed_runs.hpp carries them between MPI
// ranks). One function per type serves writing and reading (cereal's serialize); every field is listed, so a field
// added to a struct must be added here (the size checks below catch one that is not; tests/run/test_result_archive.cpp
// round-trips each type field by field).
// Free functions in the types' own namespace: cereal finds them by argument-dependent lookup.
#include "analysis/fronts.hpp"
#include "analysis/free_surface.hpp"
#include "analysis/hugoniot.hpp"
#include "analysis/poly/boundary_statistics.hpp"
#include "analysis/poly/front_line.hpp"
#include "analysis/poly/pressure_lambda.hpp"
#include "analysis/poly/seed_spread.hpp"
#include "analysis/profile.hpp"
#include "coupling/transition_coupling.hpp"
#include "dem/diagnostics.hpp"
#include "kinetics/kinetics_settings.hpp"
#include "run/poly_run.hpp"
#include "run/poly_study.hpp"
#include "run/ramp.hpp"
#include "run/runner.hpp"

#include <cereal/types/optional.hpp>
#include <cereal/types/string.hpp>
#include <cereal/types/vector.hpp>

namespace shockdem::analysis {

// A field added to one of these structs changes its size: then add it to its serialize() below (and the test).
static_assert(sizeof(LineFit) == 3 * sizeof(double) + alignof(double), "LineFit changed: update serialize()");
static_assert(sizeof(WaveState) == 8 * sizeof(double) + sizeof(LineFit), "WaveState changed: update serialize()");
static_assert(sizeof(ShockMeasurement) == sizeof(std::vector<WaveState>) + sizeof(WaveState) + 2 * sizeof(int) +
                                              2 * sizeof(double) + 2 * sizeof(std::string),
              "ShockMeasurement changed: update serialize()");
static_assert(sizeof(Profile) == sizeof(double) + 8 * sizeof(std::vector<double>), "Profile changed: update serialize()");
static_assert(sizeof(FreeSurfaceSample) == 3 * sizeof(double), "FreeSurfaceSample changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, LineFit& f) {
    ar(f.speed, f.intercept, f.rms_residual, f.points);
}

template <class Archive>
void serialize(Archive& ar, WaveState& w) {
    ar(w.us_m_s, w.up_m_s, w.sigma_xx_Pa, w.v_over_v0, w.pressure_Pa, w.deviator_Pa, w.lambda, w.temperature_K, w.fit);
}

template <class Archive>
void serialize(Archive& ar, ShockMeasurement& m) {
    ar(m.waves, m.final_state, m.snapshots_used, m.snapshots_past_far_face, m.t_first_s, m.t_last_s, m.note, m.refused);
}

template <class Archive>
void serialize(Archive& ar, Profile& p) {
    ar(p.time_s, p.x_m, p.count, p.up_m_s, p.sigma_xx_Pa, p.density_kg_m3, p.pressure_Pa, p.lambda, p.temperature_K);
}

template <class Archive>
void serialize(Archive& ar, FreeSurfaceSample& s) {
    ar(s.t_s, s.u_m_s, s.x_m);
}

// Polycrystal analysis (analysis/poly/).
static_assert(sizeof(FrontLine) == 2 * sizeof(std::vector<double>) + 2 * sizeof(double) + sizeof(std::size_t),
              "FrontLine changed: update serialize()");
static_assert(sizeof(BoundaryStatistics) == 9 * sizeof(std::size_t) + 7 * sizeof(double),
              "BoundaryStatistics changed: update serialize()");
static_assert(sizeof(PressureLambdaPoint) == 4 * sizeof(double), "PressureLambdaPoint changed: update serialize()");
static_assert(sizeof(Curve) == 2 * sizeof(std::vector<double>), "Curve changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, FrontLine& f) {
    ar(f.y_m, f.x_m, f.midline_m, f.irregularity_m, f.bins_found);
}

template <class Archive>
void serialize(Archive& ar, BoundaryStatistics& b) {
    ar(b.transformed, b.transformed_boundary, b.shocked, b.shocked_boundary, b.shocked_transformed, b.boundary_share_all,
       b.boundary_share_shocked, b.boundary_share_transformed, b.transformed_fraction_boundary,
       b.transformed_fraction_interior, b.mean_distance_transformed_m, b.mean_distance_shocked_m, b.band_boundary,
       b.band_boundary_transformed, b.band_interior, b.band_interior_transformed);
}

template <class Archive>
void serialize(Archive& ar, PressureLambdaPoint& p) {
    ar(p.time_s, p.x_m, p.pressure_Pa, p.lambda);
}

template <class Archive>
void serialize(Archive& ar, Curve& c) {
    ar(c.x, c.y);
}

} // namespace shockdem::analysis

namespace shockdem::dem {

static_assert(sizeof(Totals) == 9 * sizeof(double), "Totals changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, Totals& t) {
    ar(t.kinetic, t.potential, t.dissipated, t.piston_work, t.model_work, t.thermal_work, t.px, t.py, t.mass);
}

} // namespace shockdem::dem

namespace shockdem::kinetics {

static_assert(sizeof(KineticsStats) == 17 * sizeof(long), "KineticsStats changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, KineticsStats& k) {
    ar(k.element_steps, k.integrated, k.skipped, k.internal_steps, k.rhs_evals, k.jacobian_evals, k.root_evals,
       k.root_events, k.reinits, k.error_test_failures, k.nonlinear_failures, k.band_solves, k.closed_form, k.exact,
       k.exact_events, k.pool_growths, k.sliding);
}

} // namespace shockdem::kinetics

namespace shockdem::coupling {

static_assert(sizeof(TransitionLedger) == 5 * sizeof(double), "TransitionLedger changed: update serialize()");
static_assert(sizeof(TransitionTimings) == 3 * sizeof(double), "TransitionTimings changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, TransitionLedger& l) {
    ar(l.transformation_enthalpy_J, l.heat_conducted_J, l.heat_conducted_net_J, l.heating_J, l.thermal_work_J);
}

template <class Archive>
void serialize(Archive& ar, TransitionTimings& t) {
    ar(t.pressure_s, t.kinetics_s, t.update_s);
}

} // namespace shockdem::coupling

namespace shockdem::run {

static_assert(sizeof(RunResult) == sizeof(std::vector<analysis::Profile>) + sizeof(std::vector<analysis::FreeSurfaceSample>) +
                                       2 * sizeof(dem::Totals) + 2 * sizeof(std::int64_t) + 11 * sizeof(double) +
                                       2 * sizeof(std::size_t) + 3 * sizeof(std::int64_t) +
                                       sizeof(coupling::TransitionLedger) + sizeof(coupling::TransitionTimings) +
                                       sizeof(kinetics::KineticsStats),
              "RunResult changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, RunResult& r) {
    ar(r.analysed_profiles, r.surface, r.initial, r.final, r.steps, r.final_step, r.dt_s, r.final_time_s, r.particles,
       r.rho0_kg_m3, r.impact_speed_m_s, r.wave_speed_m_s, r.wall_s, r.particle_steps_per_s, r.setup_s, r.stepping_s,
       r.snapshot_s, r.rebalances, r.snapshots, r.contact_builds, r.broken_bonds, r.transformed_fraction, r.ledger, r.coupling_timings,
       r.kinetics_totals);
}

// The polycrystal run and its study case (poly_run.hpp, poly_study.hpp).
static_assert(sizeof(PolySnapshot) == sizeof(double) + sizeof(analysis::FrontLine) + sizeof(analysis::BoundaryStatistics) +
                                          3 * sizeof(double),
              "PolySnapshot changed: update serialize()");
static_assert(sizeof(PolyMaps) == 2 * sizeof(double) + 5 * sizeof(std::vector<double>) + 2 * sizeof(std::vector<std::int64_t>),
              "PolyMaps changed: update serialize()");
static_assert(sizeof(PolyRunResult) == sizeof(RunResult) + sizeof(std::vector<PolySnapshot>) +
                                           sizeof(std::vector<analysis::PressureLambdaPoint>) + sizeof(PolyMaps) +
                                           4 * sizeof(std::size_t) + 3 * sizeof(double) + sizeof(std::string) + sizeof(double),
              "PolyRunResult changed: update serialize()");
static_assert(sizeof(PolyCase) == 2 * sizeof(std::uint64_t) + sizeof(PolyRunResult) + sizeof(analysis::Curve) +
                                      11 * sizeof(double) + sizeof(std::size_t),
              "PolyCase changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, PolySnapshot& s) {
    ar(s.time_s, s.front, s.gb, s.transformation_midline_m, s.free_end_reached, s.transformed_fraction);
}

template <class Archive>
void serialize(Archive& ar, PolyMaps& m) {
    ar(m.time_s, m.midline_m, m.x, m.y, m.radius, m.lambda, m.pressure_Pa, m.grain, m.boundary);
}

template <class Archive>
void serialize(Archive& ar, PolyRunResult& r) {
    ar(r.run, r.snapshots, r.windows, r.maps, r.elements, r.fillers, r.grains, r.boundary_elements, r.counted_from_x_m,
       r.free_end_time_s, r.impact_speed_m_s, r.failure, r.wall_s);
}

template <class Archive>
void serialize(Archive& ar, PolyCase& c) {
    ar(c.order, c.seed, c.result, c.irregularity, c.irregularity_slope, c.final_irregularity_m, c.final_midline_m,
       c.critical_pressure_Pa, c.gb_share_transformed_early, c.gb_share_shocked_early, c.gb_share_transformed_late,
       c.gb_share_shocked_late, c.distance_transformed_early_m, c.distance_shocked_early_m, c.gb_front_preference,
       c.gb_front_snapshots);
}

static_assert(sizeof(RampSample) == 7 * sizeof(double), "RampSample changed: update serialize()");
static_assert(sizeof(RampCrossing) == 5 * sizeof(double), "RampCrossing changed: update serialize()");
static_assert(sizeof(RampResult) == 3 * sizeof(double) + 2 * sizeof(std::size_t) + sizeof(std::int64_t) +
                                        sizeof(std::vector<RampSample>) + 5 * sizeof(std::optional<RampCrossing>) +
                                        alignof(double),
              "RampResult changed: update serialize()");

template <class Archive>
void serialize(Archive& ar, RampSample& s) {
    ar(s.t_s, s.strain, s.sigma_xx_Pa, s.p_Pa, s.T_K, s.lambda, s.p_kinetics_Pa);
}

template <class Archive>
void serialize(Archive& ar, RampCrossing& c) {
    ar(c.t_s, c.sigma_xx_Pa, c.p_Pa, c.T_K, c.p_kinetics_Pa);
}

template <class Archive>
void serialize(Archive& ar, RampResult& r) {
    ar(r.strain_rate_per_s, r.elements, r.analysed, r.steps, r.dt_s, r.heating_W_kg, r.samples, r.first_growth, r.onset,
       r.half, r.element_onset, r.element_half, r.stopped_at_stress);
}

} // namespace shockdem::run
