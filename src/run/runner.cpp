#include "run/runner.hpp"

#include "core/error.hpp"
#include "io/checkpoint_archive.hpp"
#include "io/hdf5_snapshot_writer.hpp"
#include "io/timeseries_writer.hpp"
#include "run/build_simulation.hpp"
#include "ranks/ranks.hpp"
#include "dem/watchdog.hpp"
#include "run/checkpoint.hpp"
#include "run/interrupt.hpp"
#include "run/load_balance.hpp"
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

// The whole model's counts and the coupling's ledger, over ranks for a decomposed simulation (sums: their last bits
// depend on the rank count; broken bonds are counted by the rank of their first end, exactly).
struct RunSums {
    double broken_bonds = 0.0, transformed_fraction = 0.0;
    coupling::TransitionLedger ledger;
};

RunSums run_sums(const BuiltSimulation& b) {
    const dem::Simulation& sim = *b.sim;
    const coupling::TransitionCoupling* c = b.coupling.get();
    RunSums r;
    if (!b.domain) {
        r.broken_bonds = static_cast<double>(sim.broken_bonds());
        r.transformed_fraction = c ? c->transformed_fraction(sim.particles()) : 0.0;
        if (c) r.ledger = c->ledger();
        return r;
    }
    const dem::Particles& v = sim.element_particles();  // the owned elements
    double m = 0.0, ml = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        m += v.mass[i];
        ml += v.mass[i] * v.lambda[i];
    }
    const coupling::TransitionLedger L = c ? c->ledger() : coupling::TransitionLedger{};
    double s[8] = {static_cast<double>(sim.broken_bonds()), m, ml, L.transformation_enthalpy_J, L.heat_conducted_J,
                   L.heat_conducted_net_J, L.heating_J, L.thermal_work_J};
    b.domain->sum_over_processes(s);
    r.broken_bonds = s[0];
    r.transformed_fraction = c && s[1] > 0.0 ? s[2] / s[1] : 0.0;
    r.ledger = {s[3], s[4], s[5], s[6], s[7]};
    return r;
}

std::vector<double> series_row(const BuiltSimulation& b, const dem::Totals& t) {
    const dem::Simulation& sim = *b.sim;
    const RunSums r = run_sums(b);
    const coupling::TransitionLedger& L = r.ledger;
    return {static_cast<double>(sim.step_index()), sim.time(), t.kinetic, t.potential, t.dissipated, t.piston_work,
            t.model_work, t.energy(), t.px, t.py, r.broken_bonds, r.transformed_fraction, L.transformation_enthalpy_J,
            L.heat_conducted_J, L.heating_J};
}

// Everything a snapshot writes, computed once from the whole model's elements and their diagnostics.
struct SnapshotFields {
    dem::ElementDiagnostics diag;
    std::vector<double> density;
    analysis::Profile all, analysed;
};

SnapshotFields snapshot_fields(const dem::Particles& p, dem::ElementDiagnostics diag, double thickness, double time_s,
                               std::int32_t analysed_body, double bin_m) {
    SnapshotFields f;
    f.diag = std::move(diag);
    const std::size_t n = p.size();
    f.density.resize(n);
    for (std::size_t i = 0; i < n; ++i) f.density[i] = p.mass[i] / (p.cell_area[i] * f.diag.J[i] * thickness);
    const analysis::ElementColumns cols{p.x,       p.vx,           p.mass,   f.diag.sxx,
                                        f.density, f.diag.pressure, p.lambda, p.temperature};
    f.all = analysis::bin_along_x(cols, bin_m, time_s);
    std::unique_ptr<bool[]> mask(new bool[n]);
    for (std::size_t i = 0; i < n; ++i) mask[i] = p.body[i] == analysed_body;
    f.analysed = analysis::bin_along_x(cols, bin_m, time_s, std::span<const bool>(mask.get(), n));
    return f;
}

// A decomposed simulation's elements and diagnostics on rank 0, gathered in the whole model's order (the fields a
// snapshot writes); the other ranks get nothing (false).
bool gather_whole(const BuiltSimulation& b, dem::Particles& whole, dem::ElementDiagnostics& diag) {
    const dem::Simulation& sim = *b.sim;
    const dem::Particles& p = sim.particles();
    dem::ElementDiagnostics d = sim.element_diagnostics();  // the owned elements' are right (their pairs are all here)
    const std::vector<double> body(p.body.begin(), p.body.end()), grain(p.grain.begin(), p.grain.end());
    std::vector<double> id(p.id.size());
    for (std::size_t i = 0; i < id.size(); ++i) id[i] = static_cast<double>(p.id[i]);  // exact below 2^53 (slab_domain.cpp)
    const std::vector<double>* fields[] = {&p.x, &p.y, &p.vx, &p.vy, &p.mass, &p.cell_area, &p.radius, &p.lambda,
                                           &p.temperature, &p.thermal_pressure, &p.dissipated_energy,
                                           &p.dissipated_power, &body, &grain, &id, &d.sxx, &d.syy, &d.sxy, &d.J,
                                           &d.pressure};
    std::vector<std::vector<double>> w = b.domain->gather_owned(fields);
    if (w.empty()) return false;
    const std::size_t n = b.domain->whole_size();
    whole.resize(n);
    std::vector<double>* to[] = {&whole.x, &whole.y, &whole.vx, &whole.vy, &whole.mass, &whole.cell_area, &whole.radius,
                                 &whole.lambda, &whole.temperature, &whole.thermal_pressure, &whole.dissipated_energy,
                                 &whole.dissipated_power};
    for (std::size_t f = 0; f < std::size(to); ++f) *to[f] = std::move(w[f]);
    for (std::size_t i = 0; i < n; ++i) {
        whole.body[i] = static_cast<std::int32_t>(w[12][i]);
        whole.grain[i] = static_cast<std::int32_t>(w[13][i]);
        whole.id[i] = static_cast<std::int64_t>(w[14][i]);
    }
    diag.sxx = std::move(w[15]);
    diag.syy = std::move(w[16]);
    diag.sxy = std::move(w[17]);
    diag.J = std::move(w[18]);
    diag.pressure = std::move(w[19]);
    return true;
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

void write_snapshot(io::SnapshotSeries& series, const dem::Particles& p, double time_s, std::int64_t step,
                    const SnapshotFields& f) {
    io::SnapshotData s;
    s.time_s = time_s;
    s.step = step;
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

namespace {
// Ranks whose stepping times differ by more than this (largest over mean) are balanced again.
constexpr double kRebalanceAbove = 1.1;

// The free face's sample of a decomposed simulation: each rank's owned face elements, summed over ranks.
analysis::FreeSurfaceSample face_over_ranks(const analysis::FreeSurfaceProbe& face, const ranks::SlabDomain& dom,
                                            const dem::Simulation& sim) {
    const dem::Particles& p = sim.particles();
    const auto& gid = dom.global_slots();
    const auto& own = dom.owned();
    double s[3] = {0.0, 0.0, 0.0};  // mass, mass vx, x
    for (const std::uint32_t g : face.layer()) {
        const auto it = std::lower_bound(gid.begin(), gid.end(), g);
        if (it == gid.end() || *it != g) continue;
        const std::size_t i = static_cast<std::size_t>(it - gid.begin());
        if (!own[i]) continue;
        s[0] += p.mass[i];
        s[1] += p.mass[i] * p.vx[i];
        s[2] += p.x[i];
    }
    dom.sum_over_processes(s);
    analysis::FreeSurfaceSample r;
    r.t_s = sim.time();
    if (face.layer().empty() || !(s[0] > 0.0)) return r;
    r.u_m_s = s[1] / s[0];
    r.x_m = s[2] / static_cast<double>(face.layer().size());
    return r;
}
} // namespace

RunResult run_deck(const io::Deck& deck, const RunOptions& opt) {
    const auto t_setup = std::chrono::steady_clock::now();
    // Installed first: a signal while the simulation is built is acted on after the first stretch of steps.
    std::optional<SignalGuard> signals;
    if (opt.handle_signals) signals.emplace();
    check_memory(estimate_memory(deck), 1.0, deck.where("geometry.element_diameter"));
    const bool decomposed = opt.decompose && ranks::distributed();
    if (decomposed && (opt.on_snapshot || opt.stop_after_snapshot))
        throw std::logic_error("run_deck: on_snapshot / stop_after_snapshot on a decomposed run");
    RunCounters counters;
    // A restart reads the checkpoint into the whole model as one process does (checks included); a decomposed one then
    // builds its simulation from the restored elements and bonds and gives each rank its part (run/checkpoint.hpp).
    const auto restore_whole = [&](BuiltSimulation& b) {
        dem::Simulation& w = *b.sim;
        const std::size_t n = w.particles().size();
        const double deck_dt = w.dt();
        io::CheckpointReader r(*opt.restart_from);
        try {
            serialize(r, w, counters, b.coupling.get());
            check_same_deck(deck, counters, r.file_name());
            if (w.particles().size() != n)
                throw InputError(fmt::format("checkpoint has {} elements but the deck builds {}: not this deck's run",
                                             w.particles().size(), n));
            check_restored_state(w, b.coupling.get(), deck_dt, r.file_name());
            w.state_restored();
            if (b.coupling) b.coupling->state_restored(w.particles());
        } catch (const InputError& e) {
            // Name the file in every message about it (the state's own checks do not know it).
            const std::string what = e.what();
            if (what.rfind(r.file_name(), 0) == 0) throw;
            throw InputError(fmt::format("{}: {}", r.file_name(), what));
        }
    };
    BuiltSimulation built;
    if (decomposed && opt.restart_from) {
        dem::Simulation::NamedState sim_state, model_state;
        dem::Configuration restored;
        {
            BuiltSimulation whole = build_simulation(deck, false);
            restore_whole(whole);
            sim_state = named_state(*whole.sim);
            if (whole.coupling) model_state = named_state(*whole.coupling);
            restored.particles = whole.sim->particles();
            restored.bonds = whole.sim->bonds();
            restored.box = whole.sim->box();
        }
        built = build_simulation(deck, true, [&](dem::Configuration& c) {
            c.particles = std::move(restored.particles);
            c.bonds = std::move(restored.bonds);
            c.box = restored.box;
        });
        take_decomposed_state(sim_state, model_state, *built.sim, built.coupling.get());
    } else {
        built = build_simulation(deck, decomposed);
        if (opt.restart_from) restore_whole(built);
    }
    dem::Simulation& sim = *built.sim;
    ranks::SlabDomain* const dom = built.domain.get();
    const bool root = dom == nullptr || dom->rank() == 0;  // writes the files and reports progress
    // The rear free face, chosen in the built (initial) configuration, before a restart moves the elements.
    const analysis::FreeSurfaceProbe& face = built.face;
    const std::size_t n_particles = dom ? dom->whole_size() : sim.particles().size();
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

    const bool outputs = !opt.out_dir.empty();  // (a decomposed run's checkpoint is written by every rank together)
    const bool files = outputs && root;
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
        const auto t_snap = std::chrono::steady_clock::now();
        struct Clock {  // adds the snapshot's time however the lambda returns
            double& total;
            std::chrono::steady_clock::time_point t0;
            ~Clock() { total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); }
        } clock{res.snapshot_s, t_snap};
        dem::Particles gathered;
        dem::ElementDiagnostics diag;
        if (dom && !gather_whole(built, gathered, diag)) {  // a decomposed run: rank 0 takes the snapshot
            ++next_snapshot;
            ++taken;
            return;
        }
        // (The const element_diagnostics: output must not change the state; Particles::pressure is the coupling's.)
        const dem::Particles& p = dom ? gathered : sim.particles();
        SnapshotFields f = snapshot_fields(p, dom ? std::move(diag) : sim.element_diagnostics(), sim.thickness(),
                                           sim.time(), built.analysed_body, bin);
        if (files) {
            write_snapshot(*series, p, sim.time(), sim.step_index(), f);
            counters.snapshots_written = static_cast<std::int64_t>(series->size());
        }
        res.analysed_profiles.push_back(std::move(f.analysed));
        if (opt.on_snapshot) opt.on_snapshot(built);
        ++next_snapshot;
        ++taken;
    };
    const dem::StabilityWatchdog watchdog(sim, deck.run.end_time_s);
    auto sample_face = [&] {
        const analysis::FreeSurfaceSample s = dom ? face_over_ranks(face, *dom, sim) : face.sample(sim.particles(), sim.time());
        res.surface.push_back(s);
        if (surface) surface->append({static_cast<double>(sim.step_index()), s.t_s * 1e9, s.u_m_s, s.x_m});
    };
    if (!opt.restart_from) {
        const dem::Totals t0 = sim.totals();  // (collective on a decomposed run: every rank takes it)
        const std::vector<double> row = series_row(built, t0);
        if (ts) ts->append(row);
        sample_face();
        take_snapshot();
    }

    ProgressReporter progress(sim.step_index(), n_total, n_particles, static_cast<double>(deck.run.progress_every_s),
                              opt.quiet || !root, opt.progress ? *opt.progress : std::cerr);
    if (built.coupling && !dom) {  // (a decomposed run's fraction is a sum over ranks: not on one rank's clock)
        const coupling::TransitionCoupling* c = built.coupling.get();
        progress.set_extra([c, &sim] { return fmt::format("eps {:.1f} %", 100.0 * c->transformed_fraction(sim.particles())); });
    }
    const std::int64_t first_step = sim.step_index();
    const auto checkpoint = [&] {
        if (dom) write_decomposed_checkpoint(ckpt, sim, counters, built.coupling.get());  // collective; rank 0 writes
        else write_checkpoint(ckpt, sim, counters, built.coupling.get());
    };
    const std::int64_t ts_every = deck.run.timeseries_every_steps, ck_every = deck.run.checkpoint_every_steps;
    const std::int64_t sf_every = deck.run.surface_every_steps;
    bool checkpoint_current = false;
    double busy_at_balance = 0.0;  // a decomposed rank's own stepping work at the last load-balance look
    double transformed_weight = kTransformedWeight;  // its fitted cost of a transforming element (load_balance.hpp)
    double balance_cost_s = 0.0;                     // what the last load balance took (the slowest rank's)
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
        try {
            sim.advance(next - s);
            // The watchdog looks before anything of this step is written: output stays free of a diverged state.
            watchdog.check_state(sim);
        } catch (const std::exception& e) {
            // A decomposed run: the failing rank must not leave the others waiting in their next exchange (the
            // element named is this rank's own; mpirun reports the abort after this line).
            if (!dom) throw;
            std::cerr << fmt::format("shockdem: rank {} of {}: {}", dom->rank(), dom->ranks(), e.what()) << std::endl;
            ranks::abort_all(dynamic_cast<const InputError*>(&e) ? 2 : 1);
        }
        res.stepping_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t_step).count();
        const std::int64_t now = sim.step_index();
        checkpoint_current = false;
        const bool row_due = now % ts_every == 0 || now == n_total;
        if (row_due) {
            const dem::Totals t = sim.totals();
            watchdog.check_energy(sim, t);
            const std::vector<double> row = series_row(built, t);
            if (ts) ts->append(row);
        }
        if (now % sf_every == 0 || now == n_total) sample_face();
        const bool snapshot_now = next_snapshot < snaps.size() && now == snaps[next_snapshot];
        if (snapshot_now) take_snapshot();
        if (dom && snapshot_now && deck.run.load_balance) {
            // A decomposed run's load balance, looked at each snapshot: when the ranks' own work (stepping less the
            // time in messages, mostly waiting) since the last look differs by more than kRebalanceAbove, the slabs move to equal estimated cost (run/load_balance.hpp; the
            // state stays the same to the bit).
            const double busy = res.stepping_s - dom->communication_s();  // this rank's own work so far
            const BalanceLook look = look_at_balance(built, busy - busy_at_balance, transformed_weight);
            transformed_weight = look.weight;
            // Worth it when the time the slowest rank loses over a few intervals (a balance lasts several: the front
            // moves a few slab widths per run) exceeds what the last balance cost.
            if (look.imbalance > kRebalanceAbove && 4.0 * look.lost_s > balance_cost_s) {
                const auto t_balance = std::chrono::steady_clock::now();
                rebalance(built, deck, transformed_weight);
                ++res.rebalances;
                balance_cost_s = dom->max_over_processes(
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t_balance).count());
            }
            busy_at_balance = res.stepping_s - dom->communication_s();
        }
        int sig = (signals || opt.stop_on_signal) ? SignalGuard::pending() : 0;
        if (dom) sig = static_cast<int>(dom->max_over_processes(static_cast<double>(sig)));  // every rank stops alike
        if (outputs && (sig != 0 || (ck_every > 0 && now % ck_every == 0))) {
            if (sig != 0 && !snapshot_now) {
                // The last state, as a row and a snapshot (a restart drops both as off its schedule).
                if (!row_due) {
                    const std::vector<double> row = series_row(built, sim.totals());
                    if (ts) ts->append(row);
                }
                take_snapshot();
            }
            checkpoint();
            checkpoint_current = true;
        }
        if (snapshot_now && sig == 0 && opt.stop_after_snapshot && opt.stop_after_snapshot()) break;
        if (sig != 0)
            throw Interrupted(sig, fmt::format("interrupted by signal {} at step {} of {} (t = {:.6g} us){}", sig, now, n_total,
                                               sim.time() * 1e6,
                                               outputs ? fmt::format("; checkpoint and last snapshot written in {} "
                                                                     "(continue with --restart {})",
                                                                     opt.out_dir.string(), ckpt.string())
                                                       : std::string()));
        progress.update(now, sim.time());
    }
    if (outputs && !checkpoint_current) checkpoint();
    progress.finish(sim.step_index(), sim.time());
    res.final = sim.totals();
    res.steps = sim.step_index() - first_step;
    res.final_step = sim.step_index();
    res.final_time_s = sim.time();
    res.wall_s = progress.elapsed_s();
    res.particle_steps_per_s = progress.particle_steps_per_s(sim.step_index());
    res.snapshots = taken;
    res.contact_builds = sim.contacts().builds;
    const RunSums sums = run_sums(built);
    res.broken_bonds = static_cast<std::int64_t>(sums.broken_bonds);
    if (built.coupling) {
        res.transformed_fraction = sums.transformed_fraction;
        res.ledger = sums.ledger;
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
