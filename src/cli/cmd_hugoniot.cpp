// shockdem hugoniot <deck> --speeds ...: one impact per speed, each analysed for its wave fronts (speeds by a
// linear fit over time) and plateau states; one row per speed (in speed order whatever --jobs is). --out
// writes hugoniot.csv and hugoniot.h5 (the table plus every snapshot's analysed profile per speed); --plot
// draws them (scripts/plot_hugoniot.py, scripts/plot_profiles.py). --jobs runs speeds in parallel threads,
// each an in-memory run (no files, so no HDF5 calls off the main thread). Under mpirun / srun the speeds are spread
// over the ranks as well (run/distributed_runs.hpp, docs/mpi.md): rank 0 writes the table and the files, the same as
// one process writes.
#include "analysis/hugoniot.hpp"
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "core/error.hpp"
#include "io/deck.hpp"
#include "io/hdf5_file.hpp"
#include "io/table.hpp"
#include "numerics/brent_root.hpp"
#include "run/distributed_runs.hpp"
#include "run/memory_estimate.hpp"
#include "run/result_archive.hpp"
#include "run/runner.hpp"
#include "run/shock_acceptance.hpp"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::cli {
namespace {

struct HugoniotArgs {
    std::string deck;
    std::string speeds;
    std::string format = "human";
    std::vector<std::string> sets;
    bool quiet = false;
    std::string out;   // --out: hugoniot.csv + hugoniot.h5
    std::string jobs;  // --jobs: parsed by parse_jobs (empty: one per core)
    ThreadsOption threads;
    bool plot = false;
};

double parse_speed(const std::string& s) {
    const double v = parse_finite_number("--speeds", s, " (speeds are in m/s)");
    if (v <= 0) throw InputError(fmt::format("--speeds: impact speed must be positive, got {} m/s", v));
    if (v > io::kMaxImpactSpeed_m_s)
        throw InputError(fmt::format("--speeds: impact speed {} m/s is beyond the model's range (at most {} km/s)", v,
                                     io::kMaxImpactSpeed_m_s * 1e-3));
    return v;
}

// "200,400,600" or "from:to:step" (inclusive of `to` within round-off), in m/s.
std::vector<double> parse_speed_list(const std::string& text) {
    std::vector<double> out;
    if (text.find(':') != std::string::npos) {
        const std::vector<std::string> parts = split_fields(text, ':');
        if (parts.size() != 3) throw InputError(fmt::format("--speeds: '{}': a range is from:to:step", text));
        const double a = parse_speed(parts[0]), b = parse_speed(parts[1]), s = parse_speed(parts[2]);
        if (b < a) throw InputError(fmt::format("--speeds: '{}': 'to' is below 'from'", text));
        const auto n = static_cast<long long>(std::floor((b - a) / s + 1e-9));
        if (n > 1000) throw InputError(fmt::format("--speeds: '{}' gives {} impacts (at most 1000)", text, n + 1));
        for (long long k = 0; k <= n; ++k) out.push_back(a + static_cast<double>(k) * s);
    } else {
        for (const auto& field : split_fields(text, ',')) out.push_back(parse_speed(field));
    }
    return out;
}

struct SpeedResult {
    double speed = 0.0;
    std::optional<double> melt_onset_Pa;  // the material file's hugoniot_melt_onset
    double rho0_kg_m3 = 0.0;
    analysis::ShockMeasurement m;
    std::vector<analysis::Profile> profiles;  // kept only for --out
    std::vector<analysis::FreeSurfaceSample> surface;  // the rear free face's record, kept only for --out
    double wall_s = 0.0;
    template <class Archive>
    void serialize(Archive& ar) { ar(speed, melt_onset_Pa, rho0_kg_m3, m, profiles, surface, wall_s); }
};
static_assert(sizeof(SpeedResult) == 3 * sizeof(double) + sizeof(std::optional<double>) + sizeof(analysis::ShockMeasurement) +
                                         sizeof(std::vector<analysis::Profile>) +
                                         sizeof(std::vector<analysis::FreeSurfaceSample>),
              "SpeedResult changed: update serialize()");

// The columns of the table and of hugoniot.h5 with their units; the final state first, then per wave.
struct Column {
    std::string name, units;
};

std::vector<Column> table_columns(std::size_t max_waves) {
    std::vector<Column> c = {{"impact_m_s", "m/s"}, {"waves", "1"},     {"up_km_s", "km/s"}, {"sigma_xx_GPa", "GPa"},
                             {"v_over_v0", "1"},    {"us_km_s", "km/s"}, {"lambda", "1"},     {"T_K", "K"},
                             {"deviator_GPa", "GPa"}, {"above_melt_onset", "1"}};
    for (std::size_t k = 1; k <= max_waves; ++k)
        for (const Column& q : std::vector<Column>{{"us_km_s", "km/s"},
                                                   {"up_km_s", "km/s"},
                                                   {"sigma_xx_GPa", "GPa"},
                                                   {"v_over_v0", "1"},
                                                   {"lambda", "1"},
                                                   {"T_K", "K"},
                                                   {"deviator_GPa", "GPa"}})
            c.push_back({fmt::format("w{}_{}", k, q.name), q.units});
    return c;
}
// Columns of the final state and of each wave in table_columns (the row's first two are impact_m_s and waves).
constexpr std::size_t kFinalColumns = 10, kWaveColumns = 7;

// One row as numbers (NaN where a speed has fewer waves than the table) in table_columns order.
std::vector<double> row_values(const SpeedResult& r, std::size_t max_waves) {
    const double nan = std::nan("");
    std::vector<double> v = {r.speed, static_cast<double>(r.m.waves.size())};
    auto state = [&](const analysis::WaveState* s, bool us_first) {
        if (us_first) v.push_back(s ? s->us_m_s * 1e-3 : nan);
        v.push_back(s ? s->up_m_s * 1e-3 : nan);
        v.push_back(s ? s->sigma_xx_Pa * 1e-9 : nan);
        v.push_back(s ? s->v_over_v0 : nan);
        if (!us_first) v.push_back(s ? s->us_m_s * 1e-3 : nan);
        v.push_back(s ? s->lambda : nan);
        v.push_back(s ? s->temperature_K : nan);
        // sigma_xx - p of the plateau, both absolute (sigma_xx_Pa is the jump from the state ahead, which is at
        // rest and unstressed for wave 1 and for the final state measured from rest)
        v.push_back(s ? s->deviator_Pa * 1e-9 : nan);
    };
    state(r.m.waves.empty() ? nullptr : &r.m.final_state, false);
    // 1 where the row's sigma_xx is at or above the material's melt onset on its Hugoniot (the model has no melt),
    // 0 below it, NaN (an empty cell in the CSV) when the material file gives no onset.
    v.push_back(r.melt_onset_Pa ? (r.m.final_state.sigma_xx_Pa >= *r.melt_onset_Pa ? 1.0 : 0.0) : nan);
    for (std::size_t k = 0; k < max_waves; ++k) state(k < r.m.waves.size() ? &r.m.waves[k] : nullptr, true);
    return v;
}

io::Table make_table(const std::vector<SpeedResult>& results, std::size_t max_waves) {
    std::vector<std::string> names;
    for (const auto& c : table_columns(max_waves)) names.push_back(c.name);
    io::Table t(names);
    for (const auto& r : results) {
        const auto v = row_values(r, max_waves);
        std::vector<std::string> cells = {io::format_number(r.speed), std::to_string(r.m.waves.size())};
        for (std::size_t i = 2; i < v.size(); ++i) {
            // A wave this speed does not have is an empty cell; an unmeasured final state is "nan".
            const bool missing_wave = i >= kFinalColumns && (i - kFinalColumns) / kWaveColumns >= r.m.waves.size();
            const bool no_melt_onset = i == kFinalColumns - 1 && !r.melt_onset_Pa;
            cells.push_back(missing_wave || no_melt_onset ? "" : io::format_number(v[i]));
        }
        t.add_row(std::move(cells));
    }
    return t;
}

std::string speed_key(double v) { return io::format_number(v); }

// hugoniot.h5: one dataset per table column (attribute units), provenance attributes on /, per speed the rear free
// face's record under /surface/<speed>/ (t_ns, u_fs_m_s, x_face_m), and per speed the
// analysed profiles of every snapshot under /profiles/<speed>/<NNNNNN>/ (HDF5 is not thread-safe: only the
// main thread calls this, after the runs).
void write_h5(const std::filesystem::path& file, const std::vector<SpeedResult>& results,
              const std::vector<SpeedResult>& all_runs, std::size_t max_waves, const std::string& deck,
              const std::string& command_line) {
    auto f = io::h5::File::create(file);
    f.set_attribute("/", "deck", deck);
    f.set_attribute("/", "command_line", command_line);
    f.set_attribute("/", "units", std::string("per dataset: attribute 'units'; profiles are SI (m, s, m/s, Pa, kg/m3, K)"));
    f.set_attribute("/", "rows", static_cast<std::int64_t>(results.size()));
    const auto cols = table_columns(max_waves);
    std::vector<std::vector<double>> values(cols.size());
    for (const auto& r : results) {
        const auto v = row_values(r, max_waves);
        for (std::size_t i = 0; i < cols.size(); ++i) values[i].push_back(v[i]);
    }
    for (std::size_t i = 0; i < cols.size(); ++i) {
        f.write<double>("/" + cols[i].name, values[i]);
        f.set_attribute("/" + cols[i].name, "units", cols[i].units);
    }
    for (const auto& r : all_runs) {
        const std::string g = "/profiles/" + speed_key(r.speed);
        f.ensure_group(g);
        f.set_attribute(g, "impact_speed_m_s", r.speed);
        if (!r.m.refused.empty()) f.set_attribute(g, "refused", r.m.refused);
        f.set_attribute(g, "rho0_kg_m3", r.rho0_kg_m3);
        std::vector<double> times;
        for (std::size_t k = 0; k < r.profiles.size(); ++k) {
            const auto& p = r.profiles[k];
            times.push_back(p.time_s);
            const std::string s = g + fmt::format("/{:06d}", k);
            f.write<double>(s + "/x_m", p.x_m);
            f.write<double>(s + "/count", p.count);
            f.write<double>(s + "/up_m_s", p.up_m_s);
            f.write<double>(s + "/sigma_xx_Pa", p.sigma_xx_Pa);
            f.write<double>(s + "/density_kg_m3", p.density_kg_m3);
            f.write<double>(s + "/pressure_Pa", p.pressure_Pa);
            f.write<double>(s + "/lambda", p.lambda);
            f.write<double>(s + "/temperature_K", p.temperature_K);
            f.set_attribute(s, "time_s", p.time_s);
        }
        f.write<double>(g + "/time_s", times);
        f.set_attribute(g + "/time_s", "units", std::string("s"));
        // The rear free face (surface_velocity.csv of `run`): /surface/<speed>/{t_ns, u_fs_m_s, x_face_m}.
        if (!r.surface.empty()) {
            const std::string sg = "/surface/" + speed_key(r.speed);
            f.ensure_group("/surface");
            f.ensure_group(sg);
            std::vector<double> t, u, x;
            for (const auto& s : r.surface) {
                t.push_back(s.t_s * 1e9);
                u.push_back(s.u_m_s);
                x.push_back(s.x_m);
            }
            f.write<double>(sg + "/t_ns", t);
            f.write<double>(sg + "/u_fs_m_s", u);
            f.write<double>(sg + "/x_face_m", x);
            f.set_attribute(sg, "impact_speed_m_s", r.speed);
        }
    }
    f.close();
}

void draw_plots(const std::filesystem::path& out) {
    const std::string kept = fmt::format("the tables are in {}", out.string());
    require_matplotlib("--plot", kept);
    const std::string data = std::string(SHOCKDEM_SOURCE_DIR) + "/data/iron_hugoniot_experiments.csv";
    run_python_script("--plot", "plot_hugoniot.py", {(out / "hugoniot.csv").string(), out.string(), "--experiments", data}, kept);
    run_python_script("--plot", "plot_profiles.py", {(out / "hugoniot.h5").string(), out.string()}, kept);
    run_python_script("--plot", "plot_surface.py", {(out / "hugoniot.h5").string(), (out / "surface_velocity.png").string()}, kept);
}

void hugoniot_command(const HugoniotArgs& a, const std::string& command_line) {
    const auto speeds = parse_speed_list(a.speeds);
    const io::TableFormat format = io::parse_table_format(a.format);
    // This rank's share of the speeds (all of them in one process) sets how many run at once.
    const unsigned jobs = parse_jobs(a.jobs, run::runs_of_this_rank(speeds.size()));
    a.threads.apply(jobs);
    if (a.plot && a.out.empty()) throw InputError("--plot needs --out <dir> (the figures are drawn from its files)");
    // Decks are read here, before any run: a bad --set fails at once, and the workers share no parser state.
    std::vector<io::Deck> decks;
    for (double v : speeds) {
        auto sets = a.sets;
        sets.push_back(fmt::format("geometry.impact_speed={} m/s", v));
        decks.push_back(io::load_deck(a.deck, sets));
    }
    // Before any run: `jobs` runs are in memory at once, and the output directory must be creatable.
    run::check_memory(run::estimate_memory(decks.front()), jobs, decks.front().where("geometry.element_diameter"));
    if (!a.out.empty()) run::create_output_dir(a.out);
    // GSL's error handler is one process-wide pointer. Code that saves and restores it around a call
    // (dem::CubicTable) is only safe from several threads if every saved value is already "off": switch it
    // off once, here, before any worker starts, and never back on.
    numerics::disable_gsl_abort();

    const bool keep_profiles = !a.out.empty();
    std::vector<SpeedResult> results(speeds.size());
    std::atomic<std::size_t> finished{0};
    std::mutex log;
    // Speeds are taken in order. A run that fails as a computation is its speed's refusal (below); any other failure
    // (bad input) stops the sweep: no new speed starts, and the error reported (the lowest failing speed) does not
    // depend on --jobs or the number of ranks (run::for_each_run_over_ranks; rank 0 goes on with every result).
    const bool output_rank = run::for_each_run_over_ranks(speeds.size(), jobs, results, [&](std::size_t i) {
        const auto t0 = std::chrono::steady_clock::now();
        run::RunOptions opt;  // in memory: no files (no HDF5 from worker threads)
        // With several runs at once their progress lines would interleave: one line per finished speed instead.
        opt.quiet = a.quiet || jobs > 1 || ranks::distributed();
        SpeedResult& out = results[i];
        out.speed = speeds[i];
        out.melt_onset_Pa = decks[i].material.data.hugoniot_melt_onset_Pa;
        // A run that fails as a computation (the watchdog, an element's state beyond its model) is that speed's
        // refusal, not the sweep's end: the other speeds' rows are still given. Bad input still stops everything.
        run::RunResult r;
        bool run_failed = false;
        try {
            r = run::run_deck(decks[i], opt);
        } catch (const SolverError& e) {
            out.m.refused = fmt::format("the run failed: {}", e.what());
            run_failed = true;
        }
        if (!run_failed) {
            out.rho0_kg_m3 = r.rho0_kg_m3;
            out.m = run::measure_run_shock(decks[i], r);
            if (keep_profiles) {
                out.profiles = r.analysed_profiles;
                out.surface = r.surface;
            }
        }
        out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const std::size_t done = ++finished;
        std::lock_guard<std::mutex> lock(log);
        if ((jobs > 1 || ranks::distributed()) && !a.quiet)
            std::cerr << fmt::format("hugoniot: {} m/s done ({}/{}{}, {:.1f} s): {}\n", speeds[i], done,
                                     run::runs_of_this_rank(speeds.size()), run::rank_tag(),
                                     out.wall_s,
                                     run_failed ? std::string("the run failed") : fmt::format("{} wave(s)", out.m.waves.size()));
        if (!out.m.refused.empty())
            std::cerr << fmt::format("hugoniot: {} m/s: no row: {}\n", speeds[i], out.m.refused);
        else if (!out.m.note.empty())
            std::cerr << fmt::format("hugoniot: {} m/s: {}\n", speeds[i], out.m.note);
    });
    if (!output_rank) return;  // another rank: rank 0 writes the output

    // Refused speeds (run/shock_acceptance.hpp) are not rows: their numbers are no Hugoniot state. Their profiles
    // stay in hugoniot.h5 (attribute `refused`) for inspection; the command ends with exit 1 naming them.
    std::vector<SpeedResult> rows;
    std::vector<std::string> refused;
    for (const auto& r : results) {
        if (r.m.refused.empty()) rows.push_back(r);
        else refused.push_back(io::format_number(r.speed));
    }
    for (const auto& r : rows)
        if (r.melt_onset_Pa && r.m.final_state.sigma_xx_Pa >= *r.melt_onset_Pa)
            std::cerr << fmt::format("hugoniot: {} m/s: sigma_xx = {:.4g} GPa is above the material's melt onset on its "
                                     "Hugoniot ({:.4g} GPa, material file key hugoniot_melt_onset); the model has no melt "
                                     "(column above_melt_onset = 1)\n",
                                     io::format_number(r.speed), r.m.final_state.sigma_xx_Pa * 1e-9, *r.melt_onset_Pa * 1e-9);
    std::vector<run::HugoniotPoint> points;
    for (const auto& r : rows) points.push_back({r.speed, r.m.final_state.sigma_xx_Pa, r.m.final_state.v_over_v0});
    const std::vector<std::string> out_of_order = run::hugoniot_order_violations(points);
    for (const auto& o : out_of_order)
        std::cerr << fmt::format("hugoniot: rows out of Hugoniot order (sigma_xx must rise and V/V0 fall with v): {}\n", o);
    std::size_t max_waves = 0;
    for (const auto& r : rows) max_waves = std::max(max_waves, r.m.waves.size());
    const io::Table t = make_table(rows, max_waves);
    if (!a.out.empty()) {
        const std::filesystem::path out = a.out;
        {
            std::ofstream csv(out / "hugoniot.csv");
            t.print(csv, io::TableFormat::Csv);
            if (!csv) throw std::runtime_error(fmt::format("{}: cannot write", (out / "hugoniot.csv").string()));
        }
        write_h5(out / "hugoniot.h5", rows, results, max_waves, a.deck, command_line);
    }
    t.print(std::cout, format);
    if (a.plot) draw_plots(a.out);
    if (!out_of_order.empty())
        throw std::runtime_error(fmt::format("hugoniot: {} pair(s) of rows out of Hugoniot order (above)", out_of_order.size()));
    if (!refused.empty()) {
        std::string list;
        for (const auto& v : refused) list += (list.empty() ? "" : ", ") + v;
        throw std::runtime_error(fmt::format("hugoniot: no row for {} m/s ({} of {} speeds; the reasons are above)", list,
                                           refused.size(), results.size()));
    }
}

} // namespace

void add_hugoniot_command(CLI::App& app, CliState& state) {
    auto a = std::make_shared<HugoniotArgs>();
    auto* c = app.add_subcommand("hugoniot", "one impact per speed from a flyer-plate deck; prints the shock states "
                                             "(final state behind all waves, then each wave)");
    c->add_option("deck", a->deck, "the deck (its geometry.impact_speed is replaced by each speed)")->required();
    c->add_option("--speeds", a->speeds, "impact speeds in m/s: comma-separated (200,400) or from:to:step (100:600:100)")
        ->required();
    c->add_option("--format", a->format, "human (aligned table) or csv")->check(CLI::IsMember({"human", "csv"}));
    c->add_option("--set", a->sets, "override a deck key for every run (repeatable, one key=value each)")
        ->allow_extra_args(false);
    c->add_flag("--quiet", a->quiet, "no progress lines on stderr");
    c->add_option("--out", a->out, "directory for hugoniot.csv and hugoniot.h5 (table + every snapshot's profiles)");
    add_max_memory_option(*c);
    c->add_option("--jobs", a->jobs, "speeds run in parallel threads (default: one per hardware thread)");
    a->threads.add_to(*c);
    c->add_flag("--plot", a->plot, "with --out: draw the Hugoniot (Fig. 4-like) and wave-profile PNGs there "
                                   "(needs python3-matplotlib)");
    c->callback([a, &state] {
        hugoniot_command(*a, state.command_line);
        state.exit_code = 0;
    });
}

} // namespace shockdem::cli
