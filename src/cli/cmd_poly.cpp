// shockdem poly <deck> --speed <m/s> [--seeds n] [--orders 1,2] [--jobs n] [--quick] --out <dir>: the polycrystal
// study of issue 9 (run/poly_study.hpp) over several seeds, written as CSV + HDF5 + PNG figures + summary.md.
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "core/error.hpp"
#include "io/hdf5_file.hpp"
#include "run/distributed_runs.hpp"
#include "run/interrupt.hpp"
#include "run/poly_study.hpp"

#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <iostream>

namespace shockdem::cli {
namespace {

struct PolyArgs {
    std::string deck, out, orders;
    std::vector<std::string> sets;
    double speed = -1.0;
    unsigned seeds = 1;
    std::string jobs;  // empty: 1
    ThreadsOption threads;
    bool quick = false, no_png = false, quiet = false;
};

std::string ms(const analysis::MeanSpread& m, double scale) { return format_mean_spread(m, scale); }

void write_csvs(const std::filesystem::path& out, const run::PolyStudy& st) {
    std::ofstream irr(out / "irregularity.csv"), gb(out / "gb_statistics.csv"), pl(out / "pressure_lambda.csv"),
        fl(out / "front_lines.csv"), bin(out / "irregularity_binned.csv"), cur(out / "pressure_lambda_curve.csv");
    // free_end_reached = 1: after the leading wave reached the free end; left out of every statistic (poly_run.hpp).
    irr << "order,seed,time_s,midline_um,irregularity_um,bins_found,free_end_reached\n";
    gb << "order,seed,time_s,transformed,boundary_share_all,boundary_share_shocked,boundary_share_transformed,"
          "transformed_fraction_boundary,transformed_fraction_interior,mean_distance_transformed_um,"
          "mean_distance_shocked_um,epsilon_mass_fraction,transformation_midline_um,band_boundary,"
          "band_boundary_transformed,band_interior,band_interior_transformed\n";
    pl << "order,seed,time_s,x_um,pressure_GPa,lambda\n";
    fl << "order,seed,time_s,y_um,x_front_um\n";
    for (const auto& c : st.cases) {
        for (const auto& s : c.result.snapshots) {
            irr << fmt::format("{},{},{:.6g},{:.6g},{:.6g},{},{}\n", c.order, c.seed, s.time_s, s.front.midline_m * 1e6,
                               s.front.irregularity_m * 1e6, s.front.bins_found, s.free_end_reached ? 1 : 0);
            const auto& g = s.gb;
            gb << fmt::format("{},{},{:.6g},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{},{},{},{}\n", c.order,
                              c.seed, s.time_s, g.transformed, g.boundary_share_all, g.boundary_share_shocked,
                              g.boundary_share_transformed, g.transformed_fraction_boundary,
                              g.transformed_fraction_interior, g.mean_distance_transformed_m * 1e6,
                              g.mean_distance_shocked_m * 1e6, s.transformed_fraction, s.transformation_midline_m * 1e6,
                              g.band_boundary,
                              g.band_boundary_transformed, g.band_interior, g.band_interior_transformed);
            for (std::size_t k = 0; k < s.front.y_m.size(); ++k)
                fl << fmt::format("{},{},{:.6g},{:.6g},{:.6g}\n", c.order, c.seed, s.time_s, s.front.y_m[k] * 1e6,
                                  s.front.x_m[k] * 1e6);
        }
        for (const auto& w : c.result.windows)
            pl << fmt::format("{},{},{:.6g},{:.6g},{:.6g},{:.6g}\n", c.order, c.seed, w.time_s, w.x_m * 1e6,
                              w.pressure_Pa * 1e-9, w.lambda);
    }
    bin << "order,distance_um,irregularity_mean_um,irregularity_spread_um,seeds\n";
    cur << "order,pressure_GPa,lambda_mean,windows\n";
    for (const auto& o : st.orders) {
        const auto& b = o.irregularity_vs_distance;
        for (std::size_t k = 0; k < b.x.size(); ++k)
            bin << fmt::format("{},{:.6g},{:.6g},{:.6g},{}\n", o.order, b.x[k] * 1e6, b.y[k].mean * 1e6,
                               b.y[k].spread * 1e6, b.y[k].n);
        const auto& p = o.pooled_curve;
        for (std::size_t k = 0; k < p.pressure_Pa.size(); ++k)
            cur << fmt::format("{},{:.6g},{:.6g},{}\n", o.order, p.pressure_Pa[k] * 1e-9, p.lambda[k], p.count[k]);
    }
}

void write_h5(const std::filesystem::path& file, const run::PolyStudy& st, const std::string& command_line) {
    auto f = io::h5::File::create(file);
    f.ensure_group("/study");
    f.set_attribute("/study", "deck", st.deck);
    f.set_attribute("/study", "command_line", command_line);
    f.set_attribute("/study", "speed_m_s", st.speed_m_s);
    f.set_attribute("/study", "length_m", st.length_m);
    f.set_attribute("/study", "width_m", st.width_m);
    for (const auto& c : st.cases) {
        const std::string g = fmt::format("/order{}/seed{}", c.order, c.seed);
        std::vector<double> t, xm, irr, share_tr, share_sh, dist_tr;
        for (const auto& s : c.result.snapshots) {
            t.push_back(s.time_s);
            xm.push_back(s.front.midline_m);
            irr.push_back(s.front.irregularity_m);
            share_tr.push_back(s.gb.boundary_share_transformed);
            share_sh.push_back(s.gb.boundary_share_shocked);
            dist_tr.push_back(s.gb.mean_distance_transformed_m);
        }
        f.write<double>(g + "/time_s", t);
        f.write<double>(g + "/front_midline_m", xm);
        f.write<double>(g + "/front_irregularity_m", irr);
        f.write<double>(g + "/gb_share_transformed", share_tr);
        f.write<double>(g + "/gb_share_shocked", share_sh);
        f.write<double>(g + "/mean_distance_transformed_m", dist_tr);
        std::vector<double> wt, wx, wp, wl;
        for (const auto& w : c.result.windows) {
            wt.push_back(w.time_s);
            wx.push_back(w.x_m);
            wp.push_back(w.pressure_Pa);
            wl.push_back(w.lambda);
        }
        f.write<double>(g + "/windows/time_s", wt);
        f.write<double>(g + "/windows/x_m", wx);
        f.write<double>(g + "/windows/pressure_Pa", wp);
        f.write<double>(g + "/windows/lambda", wl);
        const auto& m = c.result.maps;
        f.write<double>(g + "/maps/x_m", m.x);
        f.write<double>(g + "/maps/y_m", m.y);
        f.write<double>(g + "/maps/radius_m", m.radius);
        f.write<double>(g + "/maps/lambda", m.lambda);
        f.write<double>(g + "/maps/pressure_Pa", m.pressure_Pa);
        f.write<std::int64_t>(g + "/maps/grain", m.grain);
        f.write<std::int64_t>(g + "/maps/boundary", m.boundary);
        f.set_attribute(g + "/maps", "time_s", m.time_s);
        f.set_attribute(g + "/maps", "midline_m", m.midline_m);
        f.set_attribute(g, "elements", static_cast<std::int64_t>(c.result.elements));
        f.set_attribute(g, "wall_s", c.result.run.wall_s);
    }
    f.close();
}

void write_summary(const std::filesystem::path& out, const run::PolyStudy& st, const std::string& command_line,
                   bool figures) {
    std::ofstream md(out / "summary.md");
    md << fmt::format("# Polycrystal study: {} at {} m/s\n\n", st.deck, st.speed_m_s);
    md << fmt::format("Command: `{}`\n\n", command_line);
    if (st.interrupted_by != 0)
        md << fmt::format("**Interrupted by signal {}: {} of the {} planned runs finished; the statistics below are of "
                          "those.**\n\n",
                          st.interrupted_by, st.cases.size(), st.planned_cases);
    const auto& c0 = st.cases.front().result;
    md << fmt::format("Model: {:.0f} um x {:.0f} um, {} grains, {} elements ({} fillers, {} grain-boundary elements, "
                      "{:.1f} %). Runs: {} ({} seeds x {} orders); first run: {:.1f} s wall, {:.3g} M particle-steps/s, "
                      "kinetics {:.0f} % of the wall time (0: the run ended early, see below).\n\n",
                      st.length_m * 1e6, st.width_m * 1e6, c0.grains, c0.elements, c0.fillers, c0.boundary_elements,
                      100.0 * static_cast<double>(c0.boundary_elements) / static_cast<double>(c0.elements), st.cases.size(),
                      st.cases.size() / st.orders.size(), st.orders.size(), c0.wall_s, c0.run.particle_steps_per_s * 1e-6,
                      100.0 * c0.run.coupling_timings.kinetics_s / std::max(1e-12, c0.run.wall_s));
    md << "Values are mean ± sample standard deviation over the seeds.\n\n";
    for (const auto& c : st.cases) {
        if (std::isfinite(c.result.free_end_time_s))
            md << fmt::format("- order {}, seed {}: the leading wave reached the free end by t = {:.4g} ns; that snapshot "
                              "and later ones are left out of the statistics (the release from there overtakes the "
                              "fronts); last analysed front midline {:.0f} um\n",
                              c.order, c.seed, c.result.free_end_time_s * 1e9, c.final_midline_m * 1e6);
        if (!c.result.failure.empty())
            md << fmt::format("- order {}, seed {}: {} (its snapshots up to then are analysed)\n", c.order, c.seed, c.result.failure);
        if (const long n = c.result.run.kinetics_totals.sliding; n > 0)
            md << fmt::format("- order {}, seed {}: {} element-steps ended at rest after chattering at a threshold (the "
                              "sliding rule, docs/model.md §4)\n",
                              c.order, c.seed, n);
    }
    md << "\n";
    md << "| order | irregularity growth d(sigma)/d(x_m) | final irregularity (um) | final midline (um) | GB share of "
          "transformed, early | GB share of shocked, early | GB share of transformed, late | GB share of shocked, late "
          "| mean distance to GB: transformed / shocked, early (um) | GB preference at the front | critical pressure, per "
          "seed (GPa) | critical pressure, pooled (GPa) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& o : st.orders) {
        std::vector<double> mid;
        for (const auto& c : st.cases)
            if (c.order == o.order) mid.push_back(c.final_midline_m);
        md << fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} / {} | {} | {} | {:.3g} |\n", o.order, ms(o.slope, 1.0),
                          ms(o.final_irregularity_m, 1e6), ms(analysis::mean_spread(mid), 1e6),
                          ms(o.gb_share_transformed_early, 1.0), ms(o.gb_share_shocked_early, 1.0),
                          ms(o.gb_share_transformed_late, 1.0), ms(o.gb_share_shocked_late, 1.0),
                          ms(o.distance_transformed_early_m, 1e6), ms(o.distance_shocked_early_m, 1e6),
                          ms(o.gb_front_preference, 1.0), ms(o.critical_pressure_Pa, 1e-9), o.pooled_curve.critical_pressure_Pa * 1e-9);
    }
    md << fmt::format("\nDefinitions: the front is where u - u0 = 0.5 x impact speed in each 18 um y bin (9 um x bins); x_m its "
          "mean (the equal-area midline); irregularity the standard deviation about x_m. 'Early': the first snapshot "
          "with >= 20 transformed (lambda > 0.5) elements; 'shocked': elements behind the midline. The grain-boundary "
          "statistics leave out the wall layer and the first mean grain size behind it (its interface is a boundary the "
          "shock meets first; counted from x = {:.0f} um). GB preference at the front: in the band |x - x_t| < 27 um around the "
          "midline x_t of the transformation front (the lambda = 0.5 line), "
          "the transformed fraction of boundary elements over that of interior elements, pooled over the snapshots "
          "(1: no preference). Critical pressure: "
          "lower edge of the first 0.5 GPa bin of the 27 um windows' mean pressure whose mean lambda exceeds 0.01.\n\n",
          c0.counted_from_x_m * 1e6);
    md << "Files: irregularity.csv, irregularity_binned.csv, front_lines.csv, gb_statistics.csv, pressure_lambda.csv, "
          "pressure_lambda_curve.csv, poly.h5.\n\n";
    if (figures)
        for (const auto& [png, cap] : std::vector<std::pair<std::string, std::string>>{
                 {"front_lines.png", "Front line and midline (cf. Fig. 6/7), first seed"},
                 {"irregularity.png", "Irregularity vs propagation distance, every seed and the mean ± spread (cf. Fig. 8)"},
                 {"maps.png", "lambda and pressure near the front, first seed (cf. Fig. 9)"},
                 {"gb_first.png", "Grain-boundary share of the transformed elements vs time, against the share of the shocked elements"},
                 {"pressure_lambda.png", "27 um windows: mean pressure vs lambda, with the static data anchors (cf. Fig. 10)"}})
            md << fmt::format("![{}]({})\n\n*{}*\n\n", cap, png, cap);
}

void poly_command(const PolyArgs& a, const std::string& command_line) {
    if (a.seeds < 1) throw InputError("--seeds: must be at least 1");
    const unsigned jobs = std::max(1u, parse_thread_count("--jobs", a.jobs));
    a.threads.apply(jobs);
    if (a.speed != -1.0 && !(a.speed >= 0.0 && a.speed <= 10000.0))
        throw InputError(fmt::format("--speed: {} m/s must be in [0, 10000]", a.speed));
    if (!a.no_png && !python_has_matplotlib())
        throw std::runtime_error(fmt::format("'{}' cannot import matplotlib for the figures (install python3-matplotlib, "
                                             "set SHOCKDEM_PYTHON, or pass --no-png)",
                                             python_interpreter()));
    run::PolyStudyOptions o;
    o.sets = a.sets;
    o.speed_m_s = a.speed;
    o.seeds = a.seeds;
    o.orders = parse_kinetics_orders("--orders", a.orders);
    o.jobs = jobs;
    o.quick = a.quick;
    // A line per finished run on stderr (a long study is not silent; `--quiet` silences it).
    if (!a.quiet)
        o.on_case_done = [](const run::PolyCase& c, std::size_t done, std::size_t total) {
            std::cerr << fmt::format("poly: order {} seed {} done ({}/{}{}, {:.1f} s)\n", c.order, c.seed, done, total,
                                     run::rank_tag(), c.result.wall_s);
        };
    // The output directory before the runs (a file of that name is exit 2 now, not after the study).
    const std::filesystem::path out(a.out);
    run::create_output_dir(out);
    // SIGTERM / SIGINT (a scheduler's kill, Ctrl-C): the runs in flight stop, none starts, and the study of the runs
    // that finished is written before the command ends as interrupted (a second signal ends it at once).
    run::SignalGuard signals;
    o.analysis.stop_on_signal = true;
    const run::PolyStudy st = run::run_poly_study(a.deck, o);
    if (!st.complete) return;  // another MPI rank: rank 0 writes the study
    if (st.interrupted_by != 0 && st.cases.empty())
        throw Interrupted(st.interrupted_by, fmt::format("interrupted by signal {} before any of the {} runs finished: "
                                                         "nothing written to {}",
                                                         st.interrupted_by, st.planned_cases, out.string()));
    write_csvs(out, st);
    write_h5(out / "poly.h5", st, command_line);
    if (!a.no_png) {
        run_python_script("--out", "plot_poly.py", {out.string()}, fmt::format("the tables are in {}", out.string()));
    }
    write_summary(out, st, command_line, !a.no_png);
    for (const auto& s : st.orders)
        std::cout << fmt::format("order {}: irregularity growth {} (um/um), final irregularity {} um, GB share of transformed "
                                 "(early) {} vs of shocked {}, GB preference at the front {}, critical pressure {} GPa (pooled {:.3g})\n",
                                 s.order, ms(s.slope, 1.0), ms(s.final_irregularity_m, 1e6), ms(s.gb_share_transformed_early, 1.0),
                                 ms(s.gb_share_shocked_early, 1.0), ms(s.gb_front_preference, 1.0), ms(s.critical_pressure_Pa, 1e-9),
                                 s.pooled_curve.critical_pressure_Pa * 1e-9);
    for (const auto& c : st.cases)
        if (!c.result.failure.empty()) std::cout << fmt::format("order {}, seed {}: {}\n", c.order, c.seed, c.result.failure);
    std::cout << fmt::format("wrote {}/summary.md (CSV, poly.h5{})\n", out.string(), a.no_png ? "" : ", PNG");
    if (st.interrupted_by != 0)
        throw Interrupted(st.interrupted_by, fmt::format("interrupted by signal {}: {} of {} runs finished; their study is "
                                                         "written in {} (summary.md says so)",
                                                         st.interrupted_by, st.cases.size(), st.planned_cases, out.string()));
}

} // namespace

void add_poly_command(CLI::App& app, CliState& state) {
    auto a = std::make_shared<PolyArgs>();
    auto* c = app.add_subcommand("poly", "polycrystal impact study (setup = \"polycrystal\"): front irregularity, "
                                         "grain-boundary-first transformation, p-lambda windows, over seeds");
    c->add_option("deck", a->deck, "the deck (e.g. cases/poly_coarse.toml)")->required();
    c->add_option("--speed", a->speed, "impact speed in m/s (default: the deck's)")->check(number_in(0.0, 1e4, "m/s"));
    c->add_option("--seeds", a->seeds, "number of grain seeds: the deck's seed, +1, ... (default 1)")->check(integer_in(1, 10000));
    c->add_flag("--quiet", a->quiet, "no progress line per finished run on stderr");
    c->add_option("--orders", a->orders, "kinetics orders to run, e.g. 1,2 (default: the deck's)");
    c->add_option("--jobs", a->jobs, "runs in parallel threads (default 1)");
    a->threads.add_to(*c);
    c->add_option("--out", a->out, "output directory")->required();
    c->add_option("--set", a->sets, "override a deck key before validation (repeatable)")->allow_extra_args(false);
    c->add_flag("--quick", a->quick, "CI size: 810 um x 135 um to 0.12 us (grain size kept)");
    c->add_flag("--no-png", a->no_png, "no figures (no matplotlib needed)");
    c->callback([a, &state] {
        poly_command(*a, state.command_line);
        state.exit_code = 0;
    });
}

} // namespace shockdem::cli
