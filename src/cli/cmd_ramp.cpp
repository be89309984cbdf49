// shockdem ramp: homogeneous (ramp) compression of a deck's material at constant strain rates; the transition's
// onset and half stress against the rate (run/ramp.hpp), beside the element engine through the same p(t).
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "io/deck.hpp"
#include "io/table.hpp"
#include "numerics/brent_root.hpp"
#include "run/distributed_runs.hpp"
#include "run/ramp.hpp"
#include "run/result_archive.hpp"
#include "run/runner.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <mutex>
#include <thread>

namespace shockdem::cli {

namespace {

using io::format_number;

struct RampArgs {
    std::string deck;
    std::string rates = "1e5,1e6,1e7,1e8,1e9";
    std::string to = "40 GPa";
    std::string format = "human";
    std::vector<std::string> sets;
    std::string jobs;
    ThreadsOption threads;
    std::string out;
    bool plot = false, quiet = false;
};

std::vector<double> parse_rates(const std::string& text) {
    std::vector<double> out;
    for (const auto& f : split_fields(text, ',')) {
        const double v = parse_finite_number("--strain-rates", f, " (strain rates are in 1/s)");
        if (!(v > 0.0)) throw InputError(fmt::format("--strain-rates: '{}' is not a positive strain rate (1/s)", f));
        out.push_back(v);
    }
    if (out.empty()) throw InputError("--strain-rates: no strain rate given");
    return out;
}

std::string cell(const std::optional<run::RampCrossing>& c, double (*get)(const run::RampCrossing&), int digits = 5) {
    return c ? format_number(get(*c), digits) : std::string();
}

void write_histories(const std::filesystem::path& path, const std::vector<run::RampResult>& rs) {
    std::ofstream f(path);
    if (!f) throw InputError(fmt::format("--out: cannot write {}", path.string()));
    f << "strain_rate_per_s,t_ns,strain,sigma_xx_GPa,p_GPa,p_kinetics_GPa,T_K,lambda\n";
    for (const auto& r : rs)
        for (const auto& s : r.samples)
            f << fmt::format("{:g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", r.strain_rate_per_s,
                             s.t_s / units::ns, s.strain, s.sigma_xx_Pa / units::GPa, s.p_Pa / units::GPa,
                             s.p_kinetics_Pa / units::GPa, s.T_K, s.lambda);
    f.flush();
    if (!f) throw SolverError(fmt::format("--out: writing {} failed", path.string()));
}

void ramp_command(const RampArgs& a) {
    const auto rates = parse_rates(a.rates);
    const io::TableFormat format = io::parse_table_format(a.format);
    const double to = units::parse_quantity(a.to, units::Dimension::Pressure, "--to");
    if (!(to > 0.0)) throw InputError(fmt::format("--to: must be a positive stress (got '{}')", a.to));
    if (a.plot && a.out.empty()) throw InputError("--plot needs --out <dir> (the figure is drawn from its files)");
    // This rank's share of the rates (all of them in one process; run/distributed_runs.hpp) sets how many run at once.
    const unsigned jobs = parse_jobs(a.jobs, run::runs_of_this_rank(rates.size()));
    a.threads.apply(jobs);
    const io::Deck deck = io::load_deck(a.deck, a.sets);
    if (!a.out.empty()) run::create_output_dir(a.out);
    numerics::disable_gsl_abort();  // before any worker (cmd_hugoniot.cpp says why)

    std::vector<run::RampResult> results(rates.size());
    std::mutex log;
    std::atomic<std::size_t> done{0};
    const bool output_rank = run::for_each_run_over_ranks(rates.size(), jobs, results, [&](std::size_t i) {
        const auto t0 = std::chrono::steady_clock::now();
        run::RampOptions o;
        o.strain_rate_per_s = rates[i];
        o.stop_stress_Pa = to;
        try {
            results[i] = run::run_ramp(deck, o);
        } catch (const InputError& e) {
            // a ramp refused for its rate (too long to run) names the option; a deck's own error names its key
            const std::string what = e.what();
            if (what.rfind("strain rate ", 0) == 0) throw InputError("--strain-rates: " + what);
            throw;
        }
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::size_t k = ++done;
        std::lock_guard<std::mutex> lock(log);
        if (!a.quiet)
            std::cerr << fmt::format("ramp: {:g} /s done ({}/{}{}, {:.1f} s, {} steps)\n", rates[i], k,
                                     run::runs_of_this_rank(rates.size()), run::rank_tag(), wall,
                                     results[i].steps);
    });
    if (!output_rank) return;  // another rank: rank 0 writes the table and the files

    io::Table t({"strain_rate_per_s", "onset_stress_GPa", "half_stress_GPa", "onset_p_GPa", "half_p_GPa", "onset_T_K",
                 "onset_time_ns", "half_time_ns", "element_onset_p_GPa", "element_half_p_GPa", "element_half_time_ns",
                 "final_stress_GPa", "final_lambda", "heating_W_kg", "elements", "analysed", "steps"});
    const auto gpa_sxx = [](const run::RampCrossing& c) { return c.sigma_xx_Pa / units::GPa; };
    const auto gpa_p = [](const run::RampCrossing& c) { return c.p_Pa / units::GPa; };
    const auto kelvin = [](const run::RampCrossing& c) { return c.T_K; };
    const auto ns = [](const run::RampCrossing& c) { return c.t_s / units::ns; };
    for (const auto& r : results)
        t.add_row({format_number(r.strain_rate_per_s, 4), cell(r.onset, gpa_sxx), cell(r.half, gpa_sxx), cell(r.onset, gpa_p),
                   cell(r.half, gpa_p), cell(r.onset, kelvin), cell(r.onset, ns, 6), cell(r.half, ns, 6),
                   cell(r.element_onset, gpa_p), cell(r.element_half, gpa_p), cell(r.element_half, ns, 6),
                   format_number(r.samples.back().sigma_xx_Pa / units::GPa, 5), format_number(r.samples.back().lambda, 4),
                   format_number(r.heating_W_kg, 4), std::to_string(r.elements), std::to_string(r.analysed),
                   std::to_string(r.steps)});
    FormatOption fo;
    fo.name = a.format;
    std::ostream& notes = fo.notes_stream();
    notes << fmt::format("# {}: uniaxial strain along x at constant engineering strain rates (V/V0 = 1 - rate t) to "
                         "sigma_xx = {:g} GPa; onset: mean lambda 0.01, half: 0.5 (mass-weighted over the analysed "
                         "elements, 5 d from the block's faces); element_*: the element engine along the parent phase's "
                         "pressure at the block's V/V0 (no transformation feedback) with the block's mean heating. "
                         "Empty: not reached.\n",
                         deck.file, to / units::GPa);
    t.print(std::cout, format);
    if (!a.out.empty()) {
        const std::filesystem::path out(a.out);
        {
            std::ofstream f(out / "ramp.csv");
            if (!f) throw InputError(fmt::format("--out: cannot write {}", (out / "ramp.csv").string()));
            t.print(f, io::TableFormat::Csv);
        }
        write_histories(out / "histories.csv", results);
        if (a.plot) {
            const std::string kept = fmt::format("the tables are in {}", out.string());
            require_matplotlib("--plot", kept);
            run_python_script("--plot", "plot_ramp.py",
                              {out.string(), std::string(SHOCKDEM_SOURCE_DIR) + "/data/iron_ramp_transition_smith2013.csv"},
                              kept);
        }
    }
}

} // namespace

void add_ramp_command(CLI::App& app, CliState& state) {
    auto a = std::make_shared<RampArgs>();
    auto* c = app.add_subcommand("ramp", "homogeneous (ramp) compression in uniaxial strain at constant strain rates: "
                                         "the transition's onset and half stress against the rate.\nColumns: "
                                         "strain_rate_per_s,onset_stress_GPa,half_stress_GPa,onset_p_GPa,onset_T_K,...");
    c->add_option("deck", a->deck, "the deck (its material, lattice or grains, element size and transition)")->required();
    c->add_option("--strain-rates", a->rates, "strain rates in 1/s, comma-separated (default 1e5,1e6,1e7,1e8,1e9)");
    c->add_option("--to", a->to, "stop at this mean sigma_xx (default 40 GPa)");
    c->add_option("--format", a->format, "human (aligned table) or csv")->check(CLI::IsMember({"human", "csv"}));
    c->add_option("--set", a->sets, "override a deck key (repeatable, one key=value each)")->allow_extra_args(false);
    c->add_option("--jobs", a->jobs, "strain rates run in parallel threads (default: one per hardware thread)");
    a->threads.add_to(*c);
    c->add_option("--out", a->out, "directory for ramp.csv (the table) and histories.csv (the mean state against time)");
    c->add_flag("--plot", a->plot, "with --out: draw ramp.png there, against Smith et al. 2013 (needs python3-matplotlib)");
    c->add_flag("--quiet", a->quiet, "no progress lines on stderr");
    c->callback([a, &state] {
        ramp_command(*a);
        state.exit_code = 0;
    });
}

} // namespace shockdem::cli
