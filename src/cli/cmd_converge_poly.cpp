// shockdem converge <polycrystal deck> --speed v [--diameters 9,4.5,2.25] [--seeds 3] [--orders 1,2] [--courant ...]
// [--out DIR]: the same grains at several element diameters (and Courant numbers), the study's statements per
// resolution with their seed spread, the change between successive resolutions, the observed order and a verdict
// per statement (run::poly_convergence_study). Format and columns: docs/convergence.md, "Polycrystals".
#include "cli/cmd_converge.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/threads.hpp"
#include "run/distributed_runs.hpp"
#include "run/poly_convergence.hpp"
#include "run/poly_run.hpp"
#include "run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <thread>

namespace shockdem::cli {
namespace {

using run::PolyStatement;
using run::kPolyStatements;

std::string num(double v, int digits = 6) { return converge_num(v, digits); }

PolyStatement statement(std::size_t q) { return static_cast<PolyStatement>(q); }
const run::PolyStatementInfo& info(std::size_t q) { return run::poly_statements()[q]; }

std::string mean_spread(const analysis::MeanSpread& m, double scale) { return format_mean_spread(m, scale); }

// A change paired by seed; where fewer seeds have a value at both resolutions than ran, how many did.
std::string change_cell(const analysis::MeanSpread& m, double scale, std::size_t seeds) {
    if (!std::isfinite(m.mean)) return "n/a";
    std::string s = fmt::format("{:+.3g} ± {:.3g}", m.mean * scale, m.spread * scale);
    if (m.n < seeds) s += fmt::format(" ({} of {} seeds)", m.n, seeds);
    return s;
}

std::string orders_text(const std::vector<int>& orders) {
    std::string s;
    for (int o : orders) s += (s.empty() ? "" : ",") + std::to_string(o);
    return s;
}

std::string sweep_title(const run::PolyConvergenceStudy& st, const run::PolySweep& s) {
    return fmt::format("{}, order {}", cli::sweep_title(s.kind, s.tau_rule, {st.base_courant, st.base_diameter_m, st.base_tau_s, st.base_tau_rule}),
                       s.order);
}

// The verdict of one statement in a table cell: "converged", "not converged (d ~ 1.2 um)", "undetermined".
std::string verdict_cell(const run::PolySweep& s, const run::StatementConvergence& c) {
    std::string v(run::verdict_name(c.verdict));
    if (c.verdict == run::Verdict::NotConverged && std::isfinite(c.needed_h))
        v += s.kind == run::SweepKind::Courant ? fmt::format(" (C ~ {:.2g})", c.needed_h)
                                               : fmt::format(" (d ~ {:.2g} um)", c.needed_h / units::um);
    return v;
}

// The verdict in a sentence with its numbers (display units).
std::string verdict_sentence(const run::PolySweep& s, std::size_t q) {
    const auto& c = s.statements[q];
    const double f = info(q).display;
    std::string t = fmt::format("{}: {}", poly_statement_column(statement(q)), run::verdict_name(c.verdict));
    if (std::isfinite(c.finest_change) && std::isfinite(c.finest_spread))
        t += fmt::format(" (last change {:+.3g} vs seed spread {:.3g}", c.finest_change * f, c.finest_spread * f);
    else
        t += " (";
    t += (t.back() == '(' ? "" : "; ") + c.reason;
    if (std::isfinite(c.order)) t += fmt::format("; p = {:.2f}", c.order);
    if (std::isfinite(c.needed_h))
        t += s.kind == run::SweepKind::Courant
                 ? fmt::format("; converged within the spread at C ~ {:.2g} (estimate from p)", c.needed_h)
                 : fmt::format("; converged within the spread at d ~ {:.2g} um (estimate from p)", c.needed_h / units::um);
    return t + ")";
}

std::string sweep_note(const run::PolyConvergenceStudy& st, const run::PolySweep& s) {
    std::string n;
    if (s.kind == run::SweepKind::Courant)
        n = "Only the time step changes (dt = C d / c_L): the grains, the elements and the model are the same in every run.";
    else if (s.tau_rule == run::TauRule::Scaled)
        n = "tau = d / v_m: the relaxation time, i.e. the model itself, changes with d, so these changes are not numerical "
            "convergence; only the fixed-tau sweep is.";
    else
        n = fmt::format("The same grains filled with elements of each d (fillers, wall layer, front bins follow d; the box, "
                        "grains, 27 um windows and front band stay); {}the changes are the discretisation error.",
                        s.tau_rule == run::TauRule::Fixed ? fmt::format("tau stays {} ns: ", num(st.base_tau_s / units::ns)) : "");
    n += " Changes are paired by seed (the same grains at both resolutions); converged = the last change is no larger "
         "than the seed spread at the finest resolution.";
    return n;
}

io::Table runs_table(const run::PolyConvergenceStudy& st, bool csv) {
    std::vector<std::string> cols = {"sweep", "tau_rule", "tau_ns", "courant", "diameter_um", "order", "seeds",
                                     "elements", "wall_s", "common_distance_um"};
    for (std::size_t q = 0; q < kPolyStatements; ++q) {
        cols.push_back(poly_statement_column(statement(q)));
        if (csv) cols.push_back(poly_statement_spread_column(statement(q)));
    }
    io::Table t(cols);
    const int digits = csv ? 10 : 6;
    for (const auto& r : st.rows) {
        std::vector<std::string> c = {std::string(run::sweep_name(r.sweep)), std::string(run::tau_rule_name(r.res.tau_rule)),
                                      num(r.tau_s / units::ns, digits), num(r.res.courant, digits),
                                      num(r.res.diameter_m / units::um, digits), std::to_string(r.order),
                                      std::to_string(r.seeds.size()), fmt::format("{:.0f}", r.elements),
                                      fmt::format("{:.3g}", r.wall_s), num(r.common_distance_m / units::um, digits)};
        for (std::size_t q = 0; q < kPolyStatements; ++q) {
            const double f = info(q).display;
            if (csv) {
                c.push_back(num(r.stats[q].mean * f, digits));
                c.push_back(r.stats[q].n > 1 ? num(r.stats[q].spread * f, digits) : "");
            } else {
                c.push_back(mean_spread(r.stats[q], f));
            }
        }
        t.add_row(std::move(c));
    }
    return t;
}

// Every change, order and verdict: one row each (csv: stderr block and changes.csv).
io::Table changes_table(const run::PolyConvergenceStudy& st) {
    io::Table t({"sweep", "tau_rule", "order", "statement", "kind", "h1", "h2", "h3", "value", "spread", "verdict", "needed_h"});
    for (const auto& s : st.sweeps)
        for (std::size_t q = 0; q < kPolyStatements; ++q) {
            const auto& c = s.statements[q];
            const double f = info(q).display;
            const std::vector<std::string> head = {std::string(run::sweep_name(s.kind)), std::string(run::tau_rule_name(s.tau_rule)),
                                                   std::to_string(s.order), poly_statement_column(statement(q))};
            auto row = [&](std::vector<std::string> tail) {
                std::vector<std::string> cells = head;
                cells.insert(cells.end(), tail.begin(), tail.end());
                t.add_row(std::move(cells));
            };
            for (std::size_t k = 0; k < c.changes.size(); ++k)
                row({"change", h_value(s.kind, s.h[k]), h_value(s.kind, s.h[k + 1]), "", num(c.changes[k].mean * f, 10),
                     c.changes[k].n > 1 ? num(c.changes[k].spread * f, 10) : "", "", ""});
            for (std::size_t k = 0; k < c.orders.size(); ++k)
                row({"order", h_value(s.kind, s.h[k]), h_value(s.kind, s.h[k + 1]), h_value(s.kind, s.h[k + 2]),
                     num(c.orders[k], 6), "", "", ""});
            const std::size_t n = s.h.size();
            row({"verdict", n > 1 ? h_value(s.kind, s.h[n - 2]) : "", h_value(s.kind, s.h[n - 1]), "",
                 num(c.finest_change * f, 10), num(c.finest_spread * f, 10), std::string(run::verdict_name(c.verdict)),
                 std::isfinite(c.needed_h) ? h_value(s.kind, c.needed_h) : ""});
        }
    return t;
}

io::Table sweep_table(const run::PolyConvergenceStudy& st, const run::PolySweep& s) {
    const std::size_t seeds = s.rows.empty() ? 0 : st.rows[s.rows.front()].seeds.size();
    std::vector<std::string> cols = {"statement"};
    for (double h : s.h) cols.push_back(h_label(s.kind, h));
    for (std::size_t k = 0; k + 1 < s.h.size(); ++k)
        cols.push_back(fmt::format("change {}->{}", h_label(s.kind, s.h[k]).substr(2), h_label(s.kind, s.h[k + 1]).substr(2)));
    for (std::size_t k = 0; k + 2 < s.h.size(); ++k)
        cols.push_back(s.h.size() == 3 ? std::string("p") : fmt::format("p {}", h_label(s.kind, s.h[k]).substr(2)));
    cols.push_back("verdict");
    io::Table t(cols);
    for (std::size_t q = 0; q < kPolyStatements; ++q) {
        const auto& c = s.statements[q];
        const double f = info(q).display;
        std::vector<std::string> r = {poly_statement_column(statement(q))};
        for (const auto& v : c.values) r.push_back(mean_spread(v, f));
        for (const auto& d : c.changes) r.push_back(change_cell(d, f, seeds));
        for (double p : c.orders) r.push_back(std::isfinite(p) ? fmt::format("{:.2f}", p) : "-");
        r.push_back(verdict_cell(s, c));
        t.add_row(std::move(r));
    }
    return t;
}

std::string header_line(const ConvergeArgs& a, const run::PolyConvergenceStudy& st, unsigned seeds) {
    return fmt::format("converge {} at {} m/s: polycrystal {} um x {} um, {} grains (mean size {} um); deck d = {} um, "
                       "Courant {}, tau {}; {} seeds, order {}; {} distinct resolutions, {} runs",
                       a.deck, num(st.speed_m_s), num(st.length_m / units::um), num(st.width_m / units::um), st.grains,
                       num(st.mean_grain_size_m / units::um, 4), num(st.base_diameter_m / units::um), num(st.base_courant),
                       st.base_tau_rule == run::TauRule::None
                           ? std::string("none (no transition)")
                           : fmt::format("{} ns ({})", num(st.base_tau_s / units::ns), run::tau_rule_name(st.base_tau_rule)),
                       seeds, orders_text(st.orders), st.distinct_resolutions, st.runs);
}

std::string common_distance_line(const run::PolyConvergenceStudy& st) {
    std::string s = "common distance (the smallest last analysed front midline of any run of the order; every run "
                    "reaches it, its irregularity is read where its midline first gets there):";
    for (std::size_t k = 0; k < st.orders.size(); ++k)
        s += fmt::format(" order {}: {} um", st.orders[k], num(st.common_distance_m[k] / units::um, 4));
    return s;
}

std::vector<std::string> failure_lines(const run::PolyConvergenceStudy& st) {
    std::vector<std::string> out;
    for (const auto& r : st.rows)
        for (const auto& f : r.failures)
            out.push_back(fmt::format("{} sweep, d = {} um, Courant {}, order {}, {} (its snapshots up to then are analysed)",
                                      run::sweep_name(r.sweep), num(r.res.diameter_m / units::um), num(r.res.courant),
                                      r.order, f));
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

void write_per_seed(const std::filesystem::path& file, const run::PolyConvergenceStudy& st) {
    std::vector<std::string> cols = {"sweep", "tau_rule", "courant", "diameter_um", "order", "seed", "elements", "wall_s"};
    for (std::size_t q = 0; q < kPolyStatements; ++q) cols.push_back(poly_statement_column(statement(q)));
    io::Table t(cols);
    for (const auto& r : st.rows) {
        const auto& cases = st.studies[r.study].cases;
        for (std::size_t k = 0; k < r.seeds.size(); ++k) {
            const auto c = std::find_if(cases.begin(), cases.end(),
                                        [&](const run::PolyCase& x) { return x.order == r.order && x.seed == r.seeds[k]; });
            std::vector<std::string> cells = {std::string(run::sweep_name(r.sweep)), std::string(run::tau_rule_name(r.res.tau_rule)),
                                              num(r.res.courant, 10), num(r.res.diameter_m / units::um, 10),
                                              std::to_string(r.order), std::to_string(r.seeds[k]),
                                              std::to_string(c->result.elements), fmt::format("{:.3g}", c->result.wall_s)};
            for (std::size_t q = 0; q < kPolyStatements; ++q) cells.push_back(num(r.per_seed[k][q] * info(q).display, 10));
            t.add_row(std::move(cells));
        }
    }
    std::ofstream out(file);
    t.print(out, io::TableFormat::Csv);
}

void write_summary(const std::filesystem::path& file, const ConvergeArgs& a, const run::PolyConvergenceStudy& st,
                   unsigned seeds, const std::string& command_line, bool figures) {
    std::ofstream md(file);
    md << fmt::format("# Polycrystal resolution study: {} at {} m/s\n\nCommand: `{}`\n\n", a.deck, num(st.speed_m_s), command_line);
    md << header_line(a, st, seeds) << ".\n\n";
    md << "The same Voronoi grains (seeds, grain size, box in um) are filled with elements of each diameter d. Following d: "
          "the thickness (h = d), the fillers (grains.filler_ratio x d), the wall layer (grains.wall_layer_columns "
          "columns of d), run.profile_bin, the front line's bins (2 d x d), the free-end probe (2 d) and the count that "
          "defines the 'early' instant (20 transformed elements x (d_deck / d)^2, the same transformed area). Staying in um: "
          "the box, the grains, impact speed, end time and snapshots, the 27 um p-lambda windows, the +-27 um front band, "
          "the wall exclusion (one mean grain size behind the layer). Values are mean ± sample standard deviation over "
          "the seeds; changes are paired by seed (the same grains at both resolutions). Verdict: *converged* where the "
          "last change is no larger than the seed spread at the finest resolution; otherwise *not converged*, with the "
          "d (or C) at which a refinement would change the statement by no more than the spread where the changes shrink "
          "with an observed order p (the changes scale as d^p).\n\n";
    md << common_distance_line(st) << "\n\n## Runs\n\n";
    runs_table(st, false).print(md, io::TableFormat::Markdown);
    for (const auto& s : st.sweeps) {
        md << "\n## " << sweep_title(st, s) << "\n\n";
        sweep_table(st, s).print(md, io::TableFormat::Markdown);
        md << '\n' << sweep_note(st, s) << "\n\n";
        for (std::size_t q = 0; q < kPolyStatements; ++q) md << "- " << verdict_sentence(s, q) << '\n';
    }
    const auto fails = failure_lines(st);
    if (!fails.empty()) {
        md << "\n## Runs that ended early\n\n";
        for (const auto& f : fails) md << "- " << f << '\n';
    }
    md << "\nFiles: convergence.csv (the runs), changes.csv (changes, orders, verdicts), per_seed.csv (every run).\n\n";
    if (figures)
        for (std::size_t q = 0; q < kPolyStatements; ++q)
            md << fmt::format("![{}]({}.png)\n\n*{} against the resolution: mean ± seed spread, every seed as a dot*\n\n",
                              info(q).what, info(q).name, info(q).what);
}

} // namespace

// A study in which no run reached a single analysed snapshot (every run stopped at once, e.g. a speed beyond the
// model) has nothing to report: a failed computation (exit 1) naming the speed, not an empty table and exit 0. Called
// after the tables and files are written, so what the runs said stays on record.
void refuse_if_no_statement(const run::PolyConvergenceStudy& st) {
    for (const auto& r : st.rows)
        for (const auto& v : r.per_seed)
            for (const double x : v)
                if (std::isfinite(x)) return;
    throw SolverError(fmt::format("converge: no run at {} m/s gave any statement (every run stopped before its first "
                                  "analysed snapshot; see 'ended early')", num(st.speed_m_s)));
}

void converge_poly_command(const ConvergeArgs& a, double speed, const std::string& command_line) {
    run::PolyConvergenceOptions opt;
    opt.impact_speed_m_s = speed;
    if (a.courants_given) opt.courants = parse_courants(a.courants);
    opt.diameters_m = parse_diameters_m(a.diameters_given ? a.diameters : "9,4.5,2.25");
    opt.tau_scaled = a.tau != "fixed";
    opt.tau_fixed = a.tau != "scaled";
    opt.seeds = static_cast<unsigned>(std::stoul(a.seeds));  // checked by integer_in(1, 1000)
    opt.orders = parse_kinetics_orders("--orders", a.orders);
    opt.jobs = parse_thread_count("--jobs", a.jobs);
    opt.stop_at_free_end = true;  // the statements use no snapshot from there on, and no per-snapshot table is written
    a.threads.apply(dem::jobs_or_cores(opt.jobs));
    if (a.quick) opt.overrides = run::quick_poly_overrides();
    opt.overrides.insert(opt.overrides.end(), a.sets.begin(), a.sets.end());
    const io::TableFormat format = io::parse_table_format(a.format);
    const bool csv = format == io::TableFormat::Csv;
    const bool figures = !a.out.empty() && !a.no_png;
    if (a.no_png && a.out.empty()) throw InputError("--no-png: only with --out (the figures go to that directory)");
    if (figures && !python_has_matplotlib())
        throw std::runtime_error(fmt::format("'{}' cannot import matplotlib for the figures (install python3-matplotlib, "
                                             "set SHOCKDEM_PYTHON, or pass --no-png)",
                                             python_interpreter()));
    const std::filesystem::path out(a.out);
    if (!a.out.empty()) run::create_output_dir(out);  // before the runs: a file of that name is exit 2 now
    std::ostream& notes = csv ? std::cerr : std::cout;
    const char* prefix = csv ? "# " : "";
    if (!a.quiet)
        opt.on_run_done = [&](const run::Resolution& r, int order, std::uint64_t seed, std::size_t done, std::size_t total,
                              double wall_s) {
            std::cerr << fmt::format("# converge: run {}/{}{} done (courant {}, d = {} um, tau {}, order {}, seed {}) in {:.1f} s\n",
                                     done, total, run::rank_tag(), num(r.courant), num(r.diameter_m / units::um), run::tau_rule_name(r.tau_rule),
                                     order, seed, wall_s);
        };

    const run::PolyConvergenceStudy st = run::poly_convergence_study(a.deck, opt);
    if (!st.complete) return;  // another MPI rank: rank 0 writes the study

    notes << prefix << header_line(a, st, opt.seeds) << '\n' << prefix << common_distance_line(st) << '\n';
    for (const auto& f : failure_lines(st)) notes << prefix << "ended early: " << f << '\n';
    if (st.base_tau_rule == run::TauRule::None && a.tau_given)
        notes << prefix << "--tau is ignored: the deck has no transition (material.transition = false)\n";
    if (!csv) std::cout << "\nRuns (mean ± seed spread)\n";
    runs_table(st, csv).print(std::cout, format);
    if (csv) {
        for (const auto& s : st.sweeps) {
            std::cerr << "# " << sweep_title(st, s) << ": " << sweep_note(st, s) << '\n';
            for (std::size_t q = 0; q < kPolyStatements; ++q) std::cerr << "#   " << verdict_sentence(s, q) << '\n';
        }
        changes_table(st).print(std::cerr, format);
    } else {
        for (const auto& s : st.sweeps) {
            std::cout << '\n' << sweep_title(st, s) << '\n';
            sweep_table(st, s).print(std::cout, format);
            std::cout << "note: " << sweep_note(st, s) << '\n';
            for (std::size_t q = 0; q < kPolyStatements; ++q) std::cout << "  " << verdict_sentence(s, q) << '\n';
        }
    }
    if (a.out.empty()) return refuse_if_no_statement(st);
    {
        std::ofstream f(out / "convergence.csv");
        runs_table(st, true).print(f, io::TableFormat::Csv);
        std::ofstream c(out / "changes.csv");
        changes_table(st).print(c, io::TableFormat::Csv);
    }
    write_per_seed(out / "per_seed.csv", st);
    if (figures)
        run_python_script("--out", "plot_poly_convergence.py", {out.string()},
                          fmt::format("the tables are in {}", out.string()));
    write_summary(out / "summary.md", a, st, opt.seeds, command_line, figures);
    notes << prefix << fmt::format("wrote {}/summary.md (convergence.csv, changes.csv, per_seed.csv{})\n", out.string(),
                                   figures ? ", PNG" : "");
    refuse_if_no_statement(st);
}

} // namespace shockdem::cli
