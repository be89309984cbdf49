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
#include "run/runner.hpp"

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
    ThreadsOption threads;
};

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
    finish_bench_command(*c, args, &run);
}

} // namespace shockdem::cli
