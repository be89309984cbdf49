// shockdem run <deck>: one simulation from a deck, with HDF5/XDMF snapshots, profiles, a time series and
// checkpoints (src/run/runner.hpp); --restart continues a run bit-identically from its checkpoint.
#include "analysis/hugoniot.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "io/deck.hpp"
#include "io/table.hpp"
#include "ranks/ranks.hpp"
#include "run/runner.hpp"

#include <cmath>
#include <fmt/format.h>
#include <iostream>

namespace shockdem::cli {
namespace {

struct RunArgs {
    std::string deck;
    std::string out;
    std::vector<std::string> sets;
    std::string restart;
    bool quiet = false;
    bool plot = false;
    ThreadsOption threads;
};

void run_command(const RunArgs& a) {
    a.threads.apply();
    const io::Deck deck = io::load_deck(a.deck, a.sets);
    run::RunOptions opt;
    opt.out_dir = a.out.empty() ? std::filesystem::path("out") / std::filesystem::path(a.deck).stem() : std::filesystem::path(a.out);
    if (!a.restart.empty()) opt.restart_from = a.restart;
    opt.quiet = a.quiet;
    opt.handle_signals = true;
    // Under mpirun on several ranks: one simulation decomposed over them (rank 0 writes and prints).
    opt.decompose = ranks::distributed();
    const run::RunResult r = run::run_deck(deck, opt);
    if (ranks::rank() != 0) return;
    const double e0 = io::require_finite(r.initial.energy(), "the initial energy");
    const double e1 = io::require_finite(r.final.energy(), "the final energy");
    io::require_finite(r.final.px, "the final momentum");
    std::cout << fmt::format("run {}: {} elements, dt = {:.4g} ns (c_L = {:.4g} km/s), {} steps to t = {:.4g} us, "
                             "{} snapshots\n",
                             deck.file, r.particles, r.dt_s * 1e9, r.wave_speed_m_s * 1e-3, r.steps, r.final_time_s * 1e6,
                             r.snapshots);
    std::cout << fmt::format("  energy (kinetic + potential + dissipated - piston work - model work): {:.6g} J -> {:.6g} J "
                             "(relative change {:.2e}); momentum x {:.6g} -> {:.6g} kg m/s\n",
                             e0, e1, e0 != 0 ? (e1 - e0) / std::abs(e0) : 0.0, r.initial.px, r.final.px);
    if (deck.material.transition)
        std::cout << fmt::format("  transition: epsilon mass fraction {:.4f}; model work {:.6g} J, transformation "
                                 "enthalpy {:.6g} J, heat conducted {:.6g} J (net {:.2e} J)\n",
                                 r.transformed_fraction, r.final.model_work, r.ledger.transformation_enthalpy_J,
                                 r.ledger.heat_conducted_J, r.ledger.heat_conducted_net_J);
    // The shock in the analysed body (the target, or the block in a wall impact), as `shockdem hugoniot` measures it.
    const analysis::ShockMeasurement m = run::measure_run_shock(deck, r);
    for (std::size_t k = 0; k < m.waves.size(); ++k)
        std::cout << fmt::format("  wave {}: Us = {:.4g} km/s, up = {:.4g} km/s, sigma_xx = {:.4g} GPa, V/V0 = {:.5f} "
                                 "({} snapshots from {:.3g} to {:.3g} us)\n",
                                 k + 1, io::require_finite(m.waves[k].us_m_s * 1e-3, "the wave speed Us"),
                                 io::require_finite(m.waves[k].up_m_s * 1e-3, "the particle velocity up"),
                                 io::require_finite(m.waves[k].sigma_xx_Pa * 1e-9, "sigma_xx behind the wave"),
                                 io::require_finite(m.waves[k].v_over_v0, "V/V0 behind the wave"), m.snapshots_used, m.t_first_s * 1e6, m.t_last_s * 1e6);
    if (m.waves.empty()) std::cout << "  no shock front found: " << m.note << '\n';
    else if (!m.refused.empty()) std::cout << "  not a Hugoniot state: " << m.refused << '\n';
    std::cout << fmt::format("  {:.3g} M particle-steps/s, {:.2f} s{} ({:.2f} s of it in snapshots); output in {}/ "
                             "(particles.xdmf, timeseries.csv, checkpoint.h5)\n",
                             r.particle_steps_per_s * 1e-6, r.wall_s,
                             opt.decompose ? fmt::format(" on {} ranks, {} load balance(s)", ranks::size(), r.rebalances)
                                           : std::string(),
                             r.snapshot_s,
                             opt.out_dir.string());
    if (a.plot) {
        // As hugoniot --plot: the run's files are written first; a missing matplotlib is exit 1 naming where they are.
        const std::string dir = opt.out_dir.string(), kept = fmt::format("the run's files are in {}", dir);
        require_matplotlib("--plot", kept);
        run_python_script("--plot", "plot_profiles.py", {dir, dir}, kept);
        run_python_script("--plot", "plot_surface.py", {dir, (opt.out_dir / "surface_velocity.png").string()}, kept);
    }
}

} // namespace

void add_run_command(CLI::App& app, CliState& state) {
    auto a = std::make_shared<RunArgs>();
    auto* c = app.add_subcommand("run", "run a simulation deck (cases/*.toml): HDF5 snapshots + XDMF for ParaView, "
                                        "profiles, time series, checkpoints");
    c->add_option("deck", a->deck, "the deck (TOML; format in docs/deck.md)")->required();
    c->add_option("--out", a->out, "output directory (default: out/<deck name>)");
    c->add_option("--set", a->sets, "override a deck key before validation, e.g. --set run.end_time=0.5us "
                                    "(repeatable, one key=value each)")
        ->allow_extra_args(false);
    c->add_option("--restart", a->restart, "continue from this checkpoint (checkpoint.h5 of an earlier run of the deck)");
    c->add_flag("--quiet", a->quiet, "no progress line on stderr");
    c->add_flag("--plot", a->plot, "draw the analysed body's wave profiles (profiles.png) and its rear free-surface "
                                   "velocity (surface_velocity.png) in the output directory (needs matplotlib)");
    add_max_memory_option(*c);
    a->threads.add_to(*c);
    c->callback([a, &state] {
        run_command(*a);
        state.exit_code = 0;
    });
}

} // namespace shockdem::cli
