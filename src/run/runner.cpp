#include "run/runner.hpp"

#include "core/error.hpp"
#include "io/checkpoint_archive.hpp"
#include "io/hdf5_snapshot_writer.hpp"
#include "io/timeseries_writer.hpp"
#include "run/build_simulation.hpp"
#include "dem/watchdog.hpp"
#include "run/checkpoint.hpp"
#include "run/interrupt.hpp"
#include "run/memory_estimate.hpp"
#include "run/progress.hpp"
#include "run/restart_checks.hpp"
#include "run/shock_acceptance.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

namespace shockdem::run {
namespace {

// The energy ledger (docs/model.md §7): total_energy_J = kinetic + potential + dissipated - piston_work - model_work
// is what the model conserves. model_work_J is the pair-energy change the transition causes by changing radii and
// lambda at fixed positions; transformation_enthalpy_J (sum m (H_eps - H_alpha) dlambda), heat_conducted_J and
// heating_J are bookkeeping of the element model, not terms of that sum (the study adds no latent heat to T).
// surface_velocity.csv: the rear free face (analysis/free_surface.hpp), every run.surface_every steps and the last.
const std::vector<std::string> kSurfaceColumns = {"step", "t_ns", "u_fs_m_s", "x_face_m"};
const std::vector<std::string> kSeriesColumns = {
    "step",           "time_s",      "kinetic_J",         "potential_J",      "dissipated_J",
    "piston_work_J",  "model_work_J", "total_energy_J",   "px_kg_m_s",        "py_kg_m_s",
    "broken_bonds",   "transformed_fraction", "transformation_enthalpy_J", "heat_conducted_J", "heating_J"};

// Longest run in steps: far beyond any useful run (1e11 steps of 1e4 elements is ~1e8 core-seconds) and far
// below the 2^63 where the step arithmetic of the schedule would overflow.
constexpr double kMaxSteps = 1.0e11;

std::vector<double> series_row(const dem::Simulation& sim, const coupling::TransitionCoupling* c, const dem::Totals& t) {
    const coupling::TransitionLedger L = c ? c->ledger() : coupling::TransitionLedger{};
    return {static_cast<double>(sim.step_index()), sim.time(), t.kinetic, t.potential, t.dissipated, t.piston_work,
            t.model_work, t.energy(), t.px, t.py, static_cast<double>(sim.broken_bonds()),
            c ? c->transformed_fraction(sim.particles()) : 0.0, L.transformation_enthalpy_J, L.heat_conducted_J,
            L.heating_J};
}

// Everything a snapshot writes, computed once from the simulation.
struct SnapshotFields {
    dem::ElementDiagnostics diag;
    std::vector<double> density;
    analysis::Profile all, analysed;
};

SnapshotFields snapshot_fields(const dem::Simulation& sim, std::int32_t analysed_body, double bin_m) {
    SnapshotFields f;
    // The const overload: output must not change the state (Particles::pressure belongs to the coupling).
    f.diag = sim.element_diagnostics();
    const auto& p = sim.particles();
    const std::size_t n = p.size();
    f.density.resize(n);
    for (std::size_t i = 0; i < n; ++i) f.density[i] = p.mass[i] / (p.cell_area[i] * f.diag.J[i] * sim.thickness());
    const analysis::ElementColumns cols{p.x,       p.vx,           p.mass,   f.diag.sxx,
                                        f.density, f.diag.pressure, p.lambda, p.temperature};
    f.all = analysis::bin_along_x(cols, bin_m, sim.time());
    std::unique_ptr<bool[]> mask(new bool[n]);
    for (std::size_t i = 0; i < n; ++i) mask[i] = p.body[i] == analysed_body;
    f.analysed = analysis::bin_along_x(cols, bin_m, sim.time(), std::span<const bool>(mask.get(), n));
    return f;
}

void add_profile(std::vector<io::NamedArray>& out, const std::string& prefix, const analysis::Profile& p) {
    out.push_back({prefix + "x_m", p.x_m});
    out.push_back({prefix + "count", p.count});
    out.push_back({prefix + "up_m_s", p.up_m_s});
    out.push_back({prefix + "sigma_xx_Pa", p.sigma_xx_Pa});
    out.push_back({prefix + "density_kg_m3", p.density_kg_m3});
    out.push_back({prefix + "pressure_Pa", p.pressure_Pa});
    out.push_back({prefix + "lambda", p.lambda});
    out.push_back({prefix + "temperature_K", p.temperature_K});
}

void write_snapshot(io::SnapshotSeries& series, const dem::Simulation& sim, const SnapshotFields& f) {
    const auto& p = sim.particles();
    io::SnapshotData s;
    s.time_s = sim.time();
    s.step = sim.step_index();
    s.x = p.x;
    s.y = p.y;
    s.vx = p.vx;
    s.vy = p.vy;
    s.fields = {{"mass_kg", p.mass},
                {"radius_m", p.radius},
                {"lambda", p.lambda},
                {"temperature_K", p.temperature},
                {"pressure_Pa", f.diag.pressure},
                {"thermal_pressure_Pa", p.thermal_pressure},
                {"sigma_xx_Pa", f.diag.sxx},
                {"sigma_yy_Pa", f.diag.syy},
                {"sigma_xy_Pa", f.diag.sxy},
                {"J", f.diag.J},
                {"density_kg_m3", f.density},
                {"dissipated_energy_J", p.dissipated_energy},
                {"dissipated_power_W", p.dissipated_power}};
    std::vector<std::int64_t> body(p.body.begin(), p.body.end()), grain(p.grain.begin(), p.grain.end());
    s.int_fields = {{"id", p.id}, {"body", body}, {"grain", grain}};
    add_profile(s.profile, "profile/", f.all);
    add_profile(s.profile, "profile_analysed/", f.analysed);
    series.write(s);
}

void write_checkpoint(const std::filesystem::path& file, dem::Simulation& sim, RunCounters& c,
                      coupling::TransitionCoupling* coupling) {
    io::CheckpointWriter w(file);
    serialize(w, sim, c, coupling);
    w.commit();
}

void write_deck_copy(const io::Deck& deck, const std::filesystem::path& out) {
    std::ofstream f(out / "deck.toml");
    f << "# deck " << deck.file << " as run";
    for (const auto& o : deck.overrides) f << "\n# --set " << o << " (applied on top of the text below)";
    f << "\n" << deck.text;
    f.flush();
    if (!f) throw InputError(fmt::format("output directory {}: cannot write files there (--out)", out.string()));
}

} // namespace

void create_output_dir(const std::filesystem::path& dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir, ec);
    if (ec || !std::filesystem::is_directory(dir))
        throw InputError(fmt::format("output directory {}: cannot create it ({}) (--out)", dir.string(),
                                     ec ? ec.message() : "a file of that name exists"));
}

namespace {

} // namespace

std::int64_t total_steps(const io::Deck& deck, double dt) {
    // The run ends at the step nearest end_time, the same rounding as the snapshot schedule, so a run to a
    // snapshot time ends exactly on that snapshot (and a restart from its checkpoint continues the schedule).
    const double n = deck.run.end_time_s / dt;
    if (!(n <= kMaxSteps))
        throw InputError(fmt::format("{}: end_time / dt = {:.3g} steps (dt = {:.4g} ns); at most {:g}",
                                     deck.where("run.end_time"), n, dt * 1e9, kMaxSteps));
    return std::max<std::int64_t>(1, std::llround(n));
}

std::vector<std::int64_t> snapshot_steps(const io::Deck& deck, double dt) {
    const std::int64_t n = total_steps(deck, dt);
    std::vector<std::int64_t> s;
    // The deck bounds end_time / snapshot_interval (1e6) and total_steps() the step count, so k and step stay
    // far from overflow and the loop ends.
    const double per_snapshot = deck.run.snapshot_interval_s / dt;
    for (std::int64_t k = 0;; ++k) {
        const double at = static_cast<double>(k) * per_snapshot;
        if (at >= static_cast<double>(n)) break;
        const std::int64_t step = std::llround(at);
        if (step >= n) break;
        if (s.empty() || step > s.back()) s.push_back(step);
    }
    s.push_back(n);
    return s;
}

RunResult run_deck(const io::Deck& deck, const RunOptions& opt) {
    const auto t_setup = std::chrono::steady_clock::now();
    // Installed first: a signal while the simulation is built is acted on after the first stretch of steps.
    std::optional<SignalGuard> signals;
    if (opt.handle_signals) signals.emplace();
    check_memory(estimate_memory(deck), 1.0, deck.where("geometry.element_diameter"));
    BuiltSimulation built = build_simulation(deck);
    dem::Simulation& sim = *built.sim;
    // The rear free face, from the built (initial) configuration, before a restart moves the elements.
    const analysis::FreeSurfaceProbe face(sim.particles(), built.analysed_body, 0.51 * deck.geometry.element_diameter_m);
    RunCounters counters;
    const std::size_t n_particles = sim.particles().size();
    const double deck_dt = sim.dt();
    if (opt.restart_from) {
        io::CheckpointReader r(*opt.restart_from);
        try {
            serialize(r, sim, counters, built.coupling.get());
            check_same_deck(deck, counters, r.file_name());
            if (sim.particles().size() != n_particles)
                throw InputError(fmt::format("checkpoint has {} elements but the deck builds {}: not this deck's run",
                                             sim.particles().size(), n_particles));
            check_restored_state(sim, built.coupling.get(), deck_dt, r.file_name());
            sim.state_restored();
            if (built.coupling) built.coupling->state_restored(sim.particles());
        } catch (const InputError& e) {
            // Name the file in every message about it (the state's own checks do not know it).
            const std::string what = e.what();
            if (what.rfind(r.file_name(), 0) == 0) throw;
            throw InputError(fmt::format("{}: {}", r.file_name(), what));
        }
    }
    // The record of the deck this run uses (a restart continues under the current deck's text).
    counters.deck_text = deck.text;
    stamp_fingerprint(deck, counters);
    const double dt = sim.dt();
    const std::int64_t n_total = total_steps(deck, dt);
    const std::vector<std::int64_t> snaps = snapshot_steps(deck, dt);
    const double bin = deck.run.profile_bin_m;

    RunResult res;
    res.setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
    res.particles = n_particles;
    res.dt_s = dt;
    res.rho0_kg_m3 = built.rho0_kg_m3;
    res.impact_speed_m_s = built.impact_speed_m_s;
    res.wave_speed_m_s = sim.wave_speed();
    res.initial = sim.totals();

    const bool files = !opt.out_dir.empty();
    std::unique_ptr<io::SnapshotSeries> series;
    std::unique_ptr<io::TimeSeriesWriter> ts, surface;
    const std::filesystem::path ckpt = opt.out_dir / "checkpoint.h5";
    if (files) {
        create_output_dir(opt.out_dir);
        write_deck_copy(deck, opt.out_dir);
        series = std::make_unique<io::SnapshotSeries>(opt.out_dir, "particles");
        const auto ts_file = opt.out_dir / "timeseries.csv", sf_file = opt.out_dir / "surface_velocity.csv";
        if (opt.restart_from) {
            // Re-index the earlier run's snapshots when they are in this directory (else start a new index).
            if (std::filesystem::exists(series->file_of(0))) {
                series->resume(static_cast<std::size_t>(counters.snapshots_written));
                // The earlier run's end-of-run snapshot is dropped unless this run's schedule has it too.
                const auto& idx = series->index();
                if (!idx.empty() && !std::binary_search(snaps.begin(), snaps.end(), static_cast<std::int64_t>(idx.back().step)))
                    series->drop_last();
            }
            ts = std::make_unique<io::TimeSeriesWriter>(
                std::filesystem::exists(ts_file)
                    ? io::TimeSeriesWriter::resume(ts_file, kSeriesColumns, sim.step_index(), deck.run.timeseries_every_steps)
                    : io::TimeSeriesWriter(ts_file, kSeriesColumns));
            surface = std::make_unique<io::TimeSeriesWriter>(
                std::filesystem::exists(sf_file)
                    ? io::TimeSeriesWriter::resume(sf_file, kSurfaceColumns, sim.step_index(), deck.run.surface_every_steps)
                    : io::TimeSeriesWriter(sf_file, kSurfaceColumns));
        } else {
            ts = std::make_unique<io::TimeSeriesWriter>(ts_file, kSeriesColumns);
            surface = std::make_unique<io::TimeSeriesWriter>(sf_file, kSurfaceColumns);
        }
    }
    // Index into the schedule of the next snapshot to take: the first scheduled step after the current one
    // (at the current one for a fresh run).
    auto next_snapshot = static_cast<std::size_t>(
        opt.restart_from ? std::upper_bound(snaps.begin(), snaps.end(), sim.step_index()) - snaps.begin() : 0);
    std::size_t taken = 0;
    auto take_snapshot = [&] {
        SnapshotFields f = snapshot_fields(sim, built.analysed_body, bin);
        if (files) {
            write_snapshot(*series, sim, f);
            counters.snapshots_written = static_cast<std::int64_t>(series->size());
        }
        res.analysed_profiles.push_back(std::move(f.analysed));
        if (opt.on_snapshot) opt.on_snapshot(built);
        ++next_snapshot;
        ++taken;
    };
    const dem::StabilityWatchdog watchdog(sim, deck.run.end_time_s);
    auto sample_face = [&] {
        const analysis::FreeSurfaceSample s = face.sample(sim.particles(), sim.time());
        res.surface.push_back(s);
        if (surface) surface->append({static_cast<double>(sim.step_index()), s.t_s * 1e9, s.u_m_s, s.x_m});
    };
    if (!opt.restart_from) {
        if (ts) ts->append(series_row(sim, built.coupling.get(), sim.totals()));
        sample_face();
        take_snapshot();
    }

    ProgressReporter progress(sim.step_index(), n_total, n_particles, static_cast<double>(deck.run.progress_every_s),
                              opt.quiet, opt.progress ? *opt.progress : std::cerr);
    if (built.coupling) {
        const coupling::TransitionCoupling* c = built.coupling.get();
        progress.set_extra([c, &sim] { return fmt::format("eps {:.1f} %", 100.0 * c->transformed_fraction(sim.particles())); });
    }
    const std::int64_t first_step = sim.step_index();
    const std::int64_t ts_every = deck.run.timeseries_every_steps, ck_every = deck.run.checkpoint_every_steps;
    const std::int64_t sf_every = deck.run.surface_every_steps;
    bool checkpoint_current = false;
    while (sim.step_index() < n_total) {
        const std::int64_t s = sim.step_index();
        std::int64_t next = n_total;
        if (next_snapshot < snaps.size()) next = std::min(next, snaps[next_snapshot]);
        next = std::min(next, (s / ts_every + 1) * ts_every);
        next = std::min(next, (s / sf_every + 1) * sf_every);
        if (ck_every > 0) next = std::min(next, (s / ck_every + 1) * ck_every);
        // Keep progress lines coming on long stretches without events.
        next = std::min(next, s + std::max<std::int64_t>(1, 2000000 / static_cast<std::int64_t>(std::max<std::size_t>(1, n_particles))));
        const auto t_step = std::chrono::steady_clock::now();
        sim.advance(next - s);
        res.stepping_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_step).count();
        const std::int64_t now = sim.step_index();
        checkpoint_current = false;
        // The watchdog looks before anything of this step is written: output stays free of a diverged state.
        watchdog.check_state(sim);
        const bool row_due = now % ts_every == 0 || now == n_total;
        if (row_due) {
            const dem::Totals t = sim.totals();
            watchdog.check_energy(sim, t);
            if (ts) ts->append(series_row(sim, built.coupling.get(), t));
        }
        if (now % sf_every == 0 || now == n_total) sample_face();
        const bool snapshot_now = next_snapshot < snaps.size() && now == snaps[next_snapshot];
        if (snapshot_now) take_snapshot();
        const int sig = (signals || opt.stop_on_signal) ? SignalGuard::pending() : 0;
        if (files && (sig != 0 || (ck_every > 0 && now % ck_every == 0))) {
            if (sig != 0 && !snapshot_now) {
                // The last state, as a row and a snapshot (a restart drops both as off its schedule).
                if (ts && !row_due) ts->append(series_row(sim, built.coupling.get(), sim.totals()));
                take_snapshot();
            }
            write_checkpoint(ckpt, sim, counters, built.coupling.get());
            checkpoint_current = true;
        }
        if (snapshot_now && sig == 0 && opt.stop_after_snapshot && opt.stop_after_snapshot()) break;
        if (sig != 0)
            throw Interrupted(sig, fmt::format("interrupted by signal {} at step {} of {} (t = {:.6g} us){}", sig, now, n_total,
                                               sim.time() * 1e6,
                                               files ? fmt::format("; checkpoint and last snapshot written in {} (continue "
                                                                   "with --restart {})",
                                                                   opt.out_dir.string(), ckpt.string())
                                                     : std::string()));
        progress.update(now, sim.time());
    }
    if (files && !checkpoint_current) write_checkpoint(ckpt, sim, counters, built.coupling.get());
    progress.finish(sim.step_index(), sim.time());
    res.final = sim.totals();
    res.steps = sim.step_index() - first_step;
    res.final_step = sim.step_index();
    res.final_time_s = sim.time();
    res.wall_s = progress.elapsed_s();
    res.particle_steps_per_s = progress.particle_steps_per_s(sim.step_index());
    res.snapshots = taken;
    res.contact_builds = sim.contacts().builds;
    res.broken_bonds = sim.broken_bonds();
    if (built.coupling) {
        res.transformed_fraction = built.coupling->transformed_fraction(sim.particles());
        res.ledger = built.coupling->ledger();
        res.coupling_timings = built.coupling->timings();
        res.kinetics_totals = built.coupling->engine().totals();
    }
    return res;
}

std::vector<std::string> quick_plate_overrides() {
    return {"geometry.flyer_length=1500um", "geometry.target_length=2500um", "run.end_time=0.45us",
            "run.snapshot_interval=25ns"};
}

analysis::ShockMeasurement measure_run_shock(const io::Deck& deck, const RunResult& r) {
    analysis::ShockOptions so;
    so.rho0_kg_m3 = r.rho0_kg_m3;
    so.t_min_s = 0.1 * deck.run.end_time_s;
    analysis::ShockMeasurement m = analysis::measure_shock(r.analysed_profiles, so);
    m.refused = judge_shock(deck, m).refused;
    return m;
}

MeasuredRun run_and_measure(const io::Deck& deck) {
    RunOptions opt;
    opt.quiet = true;
    MeasuredRun m;
    m.result = run_deck(deck, opt);
    m.shock = measure_run_shock(deck, m.result);
    return m;
}

} // namespace shockdem::run
