// shockdem bench coupled: the cost of the coupled transition. A deck with the transition on (default the study's flyer
// plate, cases/flyer_plate.toml, 4926 elements, at 1000 m/s: two waves, about half the target transforms; any deck
// with --deck, e.g. a polycrystal) is run in memory (no files) with the transition on and off, and a third time with
// the transition on and conduction off to isolate the heat term of the pair pass. Times the stepping alone
// (Simulation::advance; the set-up, i.e. building the model, in its own column, the snapshots' analysis left out) and
// prints element-steps per second of both runs, their ratio (cost_ratio = stepping time on / off) and the share of the
// coupled stepping time in mechanics (the force evaluation, contacts, the stepper's J and the model-work ledger),
// pressure (the mixture EOS), heat (conduction in the pair pass), kinetics (the engine) and the rest of the update.
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "core/error.hpp"
#include "dem/threads.hpp"
#include "io/deck.hpp"
#include "io/table.hpp"
#include "cli/bench_simulation.hpp"
#include "coupling/transition_coupling.hpp"
#include "ranks/ranks.hpp"
#include "run/build_simulation.hpp"
#include "run/runner.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::cli {
namespace {

struct BenchCoupledArgs {
    FormatOption format;
    std::string deck = std::string(SHOCKDEM_SOURCE_DIR) + "/cases/flyer_plate.toml";
    double speed_m_s = 1000.0;
    std::vector<std::string> sets;
    long steps = 0;  // > 0: the stepping alone, decomposed over MPI ranks under mpirun (run_steps)
    ThreadsOption threads;
};

// --steps: the deck's model built in memory and stepped `steps` steps in one call (no snapshots, no runner), the
// transition on and off; under mpirun on several ranks one simulation decomposed in slabs along x (the element model on
// each rank's owned elements), else the undecomposed one. Prints the stepping times, the ghosts and the digests of the
// final states (the same for any rank count exactly when the states are, bit for bit).
void run_steps(const BenchCoupledArgs& a, const io::Deck& deck) {
    struct Variant {
        double setup_s = 0, stepping_s = 0, fraction = 0, ghosts = 0;
        std::int64_t builds = 0, broken = 0;
        std::uint64_t digest = 0;
        std::size_t elements = 0;
    };
    const auto variant = [&](bool transition) {
        io::Deck d = deck;
        d.material.transition = transition;
        d.cold_mechanics_baseline = !transition;
        Variant v;
        const auto t0 = std::chrono::steady_clock::now();
        BenchSimulation b = make_bench_simulation(run::build_configuration(d).config, run::bond_law_material(d),
                                                  run::simulation_params(d));
        std::unique_ptr<coupling::TransitionCoupling> model;
        if (transition) {  // as run::build_simulation makes it, on the elements the model works on
            model = std::make_unique<coupling::TransitionCoupling>(d.material.data.material, run::transition_params(d),
                                                                   b.sim->element_particles());
            model->initialise(b.sim->element_particles());
            b.sim->set_element_model(model.get());
            b.sim->refresh();
        }
        v.setup_s = b.slowest(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        const auto t1 = std::chrono::steady_clock::now();
        b.sim->advance(a.steps);
        v.stepping_s = b.slowest(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count());
        double fm[2] = {0.0, 0.0};  // mass and transformed mass of the owned elements
        const dem::Particles& p = b.sim->particles();
        const auto* own = b.domain ? &b.domain->owned() : nullptr;
        double count = 0.0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (own && !(*own)[i]) continue;
            fm[0] += p.mass[i];
            fm[1] += p.mass[i] * p.lambda[i];
            count += 1.0;
        }
        double sums[3] = {fm[0], fm[1], count};
        if (b.domain) b.domain->sum_over_processes(sums);
        v.fraction = sums[0] > 0 ? sums[1] / sums[0] : 0.0;
        v.elements = static_cast<std::size_t>(sums[2]);
        v.builds = b.sim->contacts().builds;
        v.broken = b.sim->broken_bonds();  // (rank 0's count: a bond between two ranks' elements breaks on both)
        v.ghosts = b.ghosts_max();
        v.digest = state_digest(b, transition);
        return v;
    };
    const Variant off = variant(false);
    const Variant on = variant(true);
    if (ranks::rank() != 0) return;
    const double es = static_cast<double>(on.elements) * static_cast<double>(a.steps);
    io::Table t({"particles", "steps", "ranks", "threads", "setup_on_s", "stepping_on_s", "stepping_off_s",
                 "element_steps_per_s", "mechanics_element_steps_per_s", "cost_ratio", "transformed_fraction",
                 "contact_builds_on", "ghosts_per_rank_max", "state_digest_on", "state_digest_off"});
    t.add_row({std::to_string(on.elements), std::to_string(a.steps), std::to_string(ranks::size()),
               std::to_string(dem::threads()), io::format_number(on.setup_s, 4), io::format_number(on.stepping_s, 4),
               io::format_number(off.stepping_s, 4), io::format_number(es / on.stepping_s, 4),
               io::format_number(es / off.stepping_s, 4), io::format_number(on.stepping_s / off.stepping_s, 3),
               io::format_number(on.fraction, 4), std::to_string(on.builds), io::format_number(on.ghosts, 6),
               fmt::format("{:016x}", on.digest), fmt::format("{:016x}", off.digest)});
    a.format.notes_stream() << fmt::format("# {} at {} m/s, {} steps in one call, in memory, {} rank(s) x {} thread(s){}\n",
                                           deck.file, a.speed_m_s, a.steps, ranks::size(), dem::threads(),
                                           ranks::distributed() ? ", one simulation decomposed in slabs along x" : "");
    t.print(std::cout, a.format.format());
}

run::RunResult run_variant(const io::Deck& base, bool transition, bool conduction) {
    io::Deck d = base;
    d.material.transition = transition;
    // The baseline of a Mie-Grueneisen deck is its cold lattice: the same bond laws (calibrated on the cold curves),
    // no element model, so no thermal-pressure forces either (`run` refuses that as a physics run).
    d.cold_mechanics_baseline = !transition;
    if (!conduction) d.transition.thermal_conductivity_W_mK = 0.0;
    run::RunOptions opt;
    opt.quiet = true;
    return run::run_deck(d, opt);
}

void run(const BenchCoupledArgs& a) {
    if (!(a.speed_m_s > 0) || !std::isfinite(a.speed_m_s)) throw InputError("--speed: must be a positive number of m/s");
    auto sets = a.sets;
    sets.push_back(fmt::format("geometry.impact_speed={} m/s", a.speed_m_s));
    const io::Deck deck = io::load_deck(a.deck, sets);
    if (!deck.material.transition)
        throw InputError(fmt::format("{}: bench coupled needs a deck with material.transition = true", a.deck));
    if (a.steps > 0) return run_steps(a, deck);
    if (ranks::distributed())
        throw InputError("bench coupled: on several MPI ranks give --steps (the stepping alone, one simulation decomposed "
                         "over the ranks)");
    const run::RunResult off = run_variant(deck, false, true);
    const run::RunResult on = run_variant(deck, true, true);
    const run::RunResult cold = run_variant(deck, true, false);
    const double ps = static_cast<double>(on.particles) * static_cast<double>(on.steps);
    const auto& c = on.coupling_timings;
    const double coupling_s = c.pressure_s + c.kinetics_s + c.update_s;
    const double step_on = on.stepping_s, step_off = off.stepping_s;
    const double heat_s = std::max(0.0, step_on - cold.stepping_s);
    const double mech_s = std::max(0.0, step_on - coupling_s - heat_s);
    io::Table t({"particles", "steps", "setup_s", "stepping_on_s", "stepping_off_s", "element_steps_per_s",
                 "mechanics_element_steps_per_s", "cost_ratio", "share_mechanics", "share_pressure", "share_heat",
                 "share_kinetics", "share_update", "transformed_fraction", "kinetics_integrated", "kinetics_exact",
                 "kinetics_exact_events", "kinetics_closed_form", "kinetics_skipped", "kinetics_band_solves",
                 "cvode_internal_steps", "cvode_reinits", "cvode_root_evals", "contact_builds_on", "contact_builds_off",
                 "broken_bonds_on"});
    const auto& k = on.kinetics_totals;
    t.add_row({std::to_string(on.particles), std::to_string(on.steps), io::format_number(on.setup_s, 4),
               io::format_number(step_on, 4), io::format_number(step_off, 4), io::format_number(ps / step_on, 4),
               io::format_number(ps / step_off, 4), io::format_number(step_on / step_off, 3),
               io::format_number(mech_s / step_on, 3), io::format_number(c.pressure_s / step_on, 3),
               io::format_number(heat_s / step_on, 3), io::format_number(c.kinetics_s / step_on, 3),
               io::format_number(c.update_s / step_on, 3),
               io::format_number(on.transformed_fraction, 4), std::to_string(k.integrated), std::to_string(k.exact), std::to_string(k.exact_events),
               std::to_string(k.closed_form),
               std::to_string(k.skipped), std::to_string(k.band_solves), std::to_string(k.internal_steps), std::to_string(k.reinits),
               std::to_string(k.root_evals), std::to_string(on.contact_builds), std::to_string(off.contact_builds),
               std::to_string(on.broken_bonds)});
    a.format.notes_stream() << fmt::format(
        "# {} at {} m/s, in memory, {} thread(s); stepping alone timed (set-up {:.3g} s on, {:.3g} s off; with the "
        "snapshots' analysis the runs took {:.4g} s and {:.4g} s); shares of the coupled stepping time; heat from a "
        "third run with conduction off ({:.4g} s of stepping)\n",
        deck.file, a.speed_m_s, dem::threads(), on.setup_s, off.setup_s, on.wall_s, off.wall_s, cold.stepping_s);
    t.print(std::cout, a.format.format());
}

} // namespace

void add_bench_coupled_command(CLI::App& app, CliState& /*state*/) {
    auto args = std::make_shared<BenchCoupledArgs>();
    auto* c = bench_command(app).add_subcommand(
        "coupled", "cost of the coupled transition: a deck (default the flyer plate at 1000 m/s) with the transition on and "
                   "off, the stepping timed alone.\n"
                   "Columns: particles,steps,setup_s,stepping_on_s,stepping_off_s,element_steps_per_s,"
                   "mechanics_element_steps_per_s,cost_ratio,share_mechanics,share_pressure,share_heat,share_kinetics,"
                   "share_update,...");
    c->add_option("--deck", args->deck, "deck with the transition on (default cases/flyer_plate.toml)");
    c->add_option("--speed", args->speed_m_s, "impact speed [m/s] (default 1000)")->check(number_in(1.0, 1e4, "m/s"));
    c->add_option("--set", args->sets, "override a deck key (repeatable)")->allow_extra_args(false);
    c->add_option("--steps", args->steps, "step this many steps in one call instead (no snapshots); under mpirun one "
                                          "simulation decomposed over the ranks. Columns then: particles,steps,ranks,"
                                          "threads,setup_on_s,stepping_on_s,stepping_off_s,...,state_digest_on,"
                                          "state_digest_off")
        ->check(integer_in(1, 100'000'000));
    finish_bench_command(*c, args, &run);
}

} // namespace shockdem::cli
