// shockdem converge <deck> --speed v: the case rerun at several Courant numbers and element diameters
// (run::convergence_study), every Hugoniot quantity per run, the changes between successive resolutions and the
// observed order; a polycrystal deck goes to converge_poly_command (cmd_converge_poly.cpp). Format and columns:
// docs/convergence.md.
#include "cli/cmd_converge.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "core/units.hpp"
#include "dem/threads.hpp"
#include "io/table.hpp"
#include "run/convergence.hpp"
#include "run/distributed_runs.hpp"
#include "run/runner.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>
#include <thread>
#include <iostream>
#include <memory>

namespace shockdem::cli {

std::vector<double> parse_number_list(const std::string& opt, const std::string& text, const char* unit) {
    if (text.empty()) throw InputError(fmt::format("{}: the list is empty", opt));
    std::vector<double> out;
    for (const auto& field : split_fields(text, ',')) out.push_back(parse_finite_number(opt, field, unit));
    return out;
}

std::vector<double> parse_courants(const std::string& text) {
    const auto c = parse_number_list("--courant", text, "");
    for (double v : c)
        if (!(v > 0 && v < io::kCourantVerletLimit))
            throw InputError(fmt::format("--courant: {} is outside (0, {:.3f}) (the velocity-Verlet limit)", v, io::kCourantVerletLimit));
    return c;
}

std::vector<double> parse_diameters_m(const std::string& text) {
    std::vector<double> out;
    for (double d : parse_number_list("--diameters", text, " (diameters are in um)")) {
        if (!(d > 0)) throw InputError(fmt::format("--diameters: element diameter must be positive, got {} um", d));
        out.push_back(d * units::um);
    }
    return out;
}

std::string converge_num(double v, int digits) { return std::isfinite(v) ? io::format_number(v, digits) : ""; }

std::string h_label(run::SweepKind k, double h) {
    return k == run::SweepKind::Courant ? fmt::format("C={}", converge_num(h)) : fmt::format("d={}um", converge_num(h / units::um));
}
std::string h_value(run::SweepKind k, double h) {
    return k == run::SweepKind::Courant ? converge_num(h, 10) : converge_num(h / units::um, 10);
}

std::string sweep_title(run::SweepKind kind, run::TauRule rule, const SweepBase& b) {
    if (kind == run::SweepKind::Courant)
        return fmt::format("Courant sweep at d = {} um{}", converge_num(b.diameter_m / units::um),
                           b.tau_rule == run::TauRule::None ? std::string()
                                                            : fmt::format(", tau = {} ns", converge_num(b.tau_s / units::ns)));
    switch (rule) {
    case run::TauRule::Scaled: return fmt::format("Diameter sweep at Courant {}, tau = d / v_m (scaled)", converge_num(b.courant));
    case run::TauRule::Fixed:
        return fmt::format("Diameter sweep at Courant {}, tau = {} ns (fixed)", converge_num(b.courant), converge_num(b.tau_s / units::ns));
    case run::TauRule::None: break;
    }
    return fmt::format("Diameter sweep at Courant {}", converge_num(b.courant));
}

namespace {

std::string num(double v, int digits = 6) { return converge_num(v, digits); }

std::string sweep_title(const run::ConvergenceStudy& st, const run::Sweep& s) {
    return cli::sweep_title(s.kind, s.tau_rule, {st.base_courant, st.base_diameter_m, st.base_tau_s, st.base_tau_rule});
}

// What the sweep shows, in plain words, from its numbers.
std::string sweep_note(const run::ConvergenceStudy& st, const run::Sweep& s) {
    std::string n;
    const auto& rows = st.rows;
    if (s.kind == run::SweepKind::Courant)
        n = "Only the time step changes (dt = C d / c_L); the model and the lattice are the same in every run.";
    else if (s.tau_rule == run::TauRule::Scaled) {
        std::string taus;
        for (std::size_t r : s.rows) taus += (taus.empty() ? "" : ", ") + num(rows[r].tau_s / units::ns);
        n = fmt::format("tau = d / v_m is {} ns here: the relaxation time, i.e. the model itself, changes with d, so these "
                        "changes are not numerical convergence; only the fixed-tau sweep is.", taus);
    } else {
        n = fmt::format("Element diameter, thickness, width ({} rows) and profile bin scale with d; {}the model is the same "
                        "in every run, so the changes are the discretisation error.",
                        num(st.rows_across, 3),
                        s.tau_rule == run::TauRule::Fixed ? fmt::format("tau stays {} ns: ", num(st.base_tau_s / units::ns)) : "");
    }
    std::vector<std::size_t> waves;
    for (std::size_t r : s.rows) waves.push_back(rows[r].m.waves.size());
    if (std::adjacent_find(waves.begin(), waves.end(), std::not_equal_to<>()) != waves.end()) {
        std::string w;
        for (auto k : waves) w += (w.empty() ? "" : ", ") + std::to_string(k);
        n += fmt::format(" The runs see different numbers of waves ({}): the per-wave columns do not compare one to one.", w);
    }
    if (s.diffs.empty()) return n;
    // The finest pair: the largest relative change and the final Us.
    const std::size_t k = s.diffs.size() - 1, us = 3;
    double worst = -1;
    std::size_t worst_q = 0;
    for (std::size_t q = 0; q < st.quantities.size(); ++q) {
        const double rel = std::abs(s.diffs[k][q] / s.values[k + 1][q]);
        if (std::isfinite(rel) && rel > worst) worst = rel, worst_q = q;
    }
    const std::string pair = fmt::format("{} -> {}", h_label(s.kind, s.h[k]), h_label(s.kind, s.h[k + 1]));
    if (worst >= 0)
        n += fmt::format(" From {} the largest change is {:.3g} % ({}); us_km_s changes by {:.3g} %.", pair, 100 * worst,
                         st.quantities[worst_q].name, 100 * std::abs(s.diffs[k][us] / s.values[k + 1][us]));
    if (worst >= 0 && worst < 1e-4)
        n += " That is below 0.01 %, at the level of the front fits' noise: converged, and p measures noise.";
    if (s.orders.empty()) return n;
    const std::size_t t = s.orders.size() - 1;
    double pmin = INFINITY, pmax = -INFINITY;
    int defined = 0, oscillating = 0;
    for (std::size_t q = 0; q < st.quantities.size(); ++q) {
        const double p = s.orders[t][q];
        if (std::isfinite(p)) ++defined, pmin = std::min(pmin, p), pmax = std::max(pmax, p);
        if (s.diffs[t][q] * s.diffs[t + 1][q] < 0) ++oscillating;
    }
    if (defined)
        n += fmt::format(" Observed order over {} -> {}: us_km_s p = {}; all quantities p in [{:.3g}, {:.3g}].",
                         h_label(s.kind, s.h[t]),
                         h_label(s.kind, s.h[t + 2]), std::isfinite(s.orders[t][us]) ? fmt::format("{:.3g}", s.orders[t][us]) : "-",
                         pmin, pmax);
    if (oscillating)
        n += fmt::format(" {} of {} quantities change direction between the pairs (not monotone: their p is not an order).",
                         oscillating, st.quantities.size());
    return n;
}

void converge_command(const ConvergeArgs& a, const std::string& command_line) {
    const double speed = parse_finite_number("--speed", a.speed, " (m/s)");
    if (!(speed > 0)) throw InputError(fmt::format("--speed: impact speed must be positive, got {} m/s", speed));
    // The deck's set-up decides the study (the --quick sizes differ: plates or the polycrystal box).
    if (io::load_deck(a.deck, a.sets).geometry.setup == io::SetupKind::Polycrystal) {
        converge_poly_command(a, speed, command_line);
        return;
    }
    if (!a.poly_only_given.empty())
        throw InputError(fmt::format("{}: only for polycrystal decks (geometry.setup = \"polycrystal\"); {} is a {} deck",
                                     a.poly_only_given.front(), a.deck, "flyer/wall"));
    run::ConvergenceOptions opt;
    opt.impact_speed_m_s = speed;
    opt.courants = parse_courants(a.courants);
    opt.diameters_m = parse_diameters_m(a.diameters);
    opt.tau_scaled = a.tau != "fixed";
    opt.tau_fixed = a.tau != "scaled";
    opt.jobs = parse_thread_count("--jobs", a.jobs);
    a.threads.apply(dem::jobs_or_cores(opt.jobs));
    if (a.quick) opt.overrides = run::quick_plate_overrides();
    opt.overrides.insert(opt.overrides.end(), a.sets.begin(), a.sets.end());
    const io::TableFormat format = io::parse_table_format(a.format);
    const bool csv = format == io::TableFormat::Csv;
    std::ostream& notes = csv ? std::cerr : std::cout;
    const char* prefix = csv ? "# " : "";
    if (!a.quiet)
        opt.on_run_done = [&](const run::Resolution& r, std::size_t done, std::size_t total, double wall_s) {
            std::cerr << fmt::format("# converge: run {}/{}{} done (courant {}, d = {} um, tau {}) in {:.1f} s\n", done, total,
                                     run::rank_tag(), num(r.courant), num(r.diameter_m / units::um),
                                     run::tau_rule_name(r.tau_rule), wall_s);
        };

    const run::ConvergenceStudy st = run::convergence_study(a.deck, opt);
    if (!st.complete) return;  // another MPI rank: rank 0 writes the study

    notes << fmt::format("{}converge {} at {} m/s: deck d = {} um, Courant {}, {} rows across, tau {}; {} distinct runs\n",
                         prefix, a.deck, num(speed), num(st.base_diameter_m / units::um), num(st.base_courant),
                         num(st.rows_across, 3),
                         st.base_tau_rule == run::TauRule::None
                             ? std::string("none (no transition)")
                             : fmt::format("{} ns ({})", num(st.base_tau_s / units::ns), run::tau_rule_name(st.base_tau_rule)),
                         st.distinct_runs);
    if (st.base_tau_rule == run::TauRule::None && a.tau_given)
        notes << prefix << "--tau is ignored: the deck has no transition (material.transition = false)\n";

    // One row per run.
    std::vector<std::string> cols = {"sweep", "courant", "diameter_um", "tau_ns", "tau_rule", "waves"};
    for (const auto& q : st.quantities) cols.push_back(q.name);
    io::Table runs(cols);
    const int digits = csv ? 10 : 6;
    for (const auto& row : st.rows) {
        std::vector<std::string> c = {std::string(run::sweep_name(row.sweep)), num(row.res.courant, digits),
                                      num(row.res.diameter_m / units::um, digits), num(row.tau_s / units::ns, digits),
                                      std::string(run::tau_rule_name(row.res.tau_rule)), std::to_string(row.m.waves.size())};
        const auto v = run::hugoniot_values(row.m, st.max_waves);
        for (std::size_t q = 0; q < v.size(); ++q) c.push_back(num(v[q] * st.quantities[q].display, digits));
        if (row.m.waves.empty())
            for (std::size_t q = 0; q < 4; ++q) c[6 + q] = "nan";
        runs.add_row(std::move(c));
    }
    if (!csv) std::cout << "\nRuns\n";
    runs.print(std::cout, format);
    // A run whose state `hugoniot` would refuse (run/shock_acceptance.hpp) is still a run of the study, but say so.
    for (const auto& row : st.rows)
        if (!row.m.refused.empty() && !row.m.waves.empty())
            notes << fmt::format("{}note: courant {}, d = {} um: not a Hugoniot state: {}\n", prefix, num(row.res.courant),
                                 num(row.res.diameter_m / units::um), row.m.refused);

    if (csv) {
        // Differences and orders: one CSV block on stderr (lines not starting with '#').
        std::vector<std::string> dc = {"sweep", "tau_rule", "kind", "h1", "h2", "h3", "ratio"};
        for (const auto& q : st.quantities) dc.push_back(q.name);
        io::Table d(dc);
        for (const auto& s : st.sweeps) {
            for (std::size_t k = 0; k < s.diffs.size(); ++k) {
                std::vector<std::string> c = {std::string(run::sweep_name(s.kind)), std::string(run::tau_rule_name(s.tau_rule)),
                                              "diff", h_value(s.kind, s.h[k]), h_value(s.kind, s.h[k + 1]), "",
                                              num(s.pair_ratio[k], 10)};
                for (std::size_t q = 0; q < st.quantities.size(); ++q) c.push_back(num(s.diffs[k][q] * st.quantities[q].display, 10));
                d.add_row(std::move(c));
            }
            for (std::size_t k = 0; k < s.orders.size(); ++k) {
                std::vector<std::string> c = {std::string(run::sweep_name(s.kind)), std::string(run::tau_rule_name(s.tau_rule)),
                                              "order", h_value(s.kind, s.h[k]), h_value(s.kind, s.h[k + 1]),
                                              h_value(s.kind, s.h[k + 2]), num(s.triple_ratio[k], 10)};
                for (std::size_t q = 0; q < st.quantities.size(); ++q) c.push_back(num(s.orders[k][q], 6));
                d.add_row(std::move(c));
            }
        }
        for (const auto& s : st.sweeps) std::cerr << "# " << sweep_title(st, s) << ": " << sweep_note(st, s) << '\n';
        d.print(std::cerr, format);
        return;
    }
    // Human: per sweep, quantity by quantity: the values, the changes between successive resolutions, the order.
    for (const auto& s : st.sweeps) {
        std::cout << '\n' << sweep_title(st, s) << '\n';
        std::vector<std::string> c = {"quantity"};
        for (double h : s.h) c.push_back(h_label(s.kind, h));
        for (std::size_t k = 0; k < s.diffs.size(); ++k)
            c.push_back(fmt::format("diff {}->{}", h_label(s.kind, s.h[k]).substr(2), h_label(s.kind, s.h[k + 1]).substr(2)));
        for (std::size_t k = 0; k < s.orders.size(); ++k)
            c.push_back(s.orders.size() == 1 ? std::string("p") : fmt::format("p {}", h_label(s.kind, s.h[k]).substr(2)));
        io::Table t(c);
        for (std::size_t q = 0; q < st.quantities.size(); ++q) {
            const double f = st.quantities[q].display;
            std::vector<std::string> r = {st.quantities[q].name};
            for (const auto& v : s.values) r.push_back(num(v[q] * f));
            for (const auto& d : s.diffs) r.push_back(num(d[q] * f, 3));
            for (const auto& p : s.orders) r.push_back(std::isfinite(p[q]) ? fmt::format("{:.2f}", p[q]) : "-");
            t.add_row(std::move(r));
        }
        t.print(std::cout, format);
        std::cout << "note: " << sweep_note(st, s) << '\n';
    }
}

} // namespace

void add_converge_command(CLI::App& app, CliState& state) {
    auto a = std::make_shared<ConvergeArgs>();
    auto* c = app.add_subcommand("converge", "resolution study of a deck: reruns it at several Courant numbers and "
                                             "element diameters and prints every Hugoniot quantity per run (a "
                                             "polycrystal: the study's statements over seeds), the changes between "
                                             "successive resolutions and the observed order");
    c->add_option("deck", a->deck, "the deck (flyer-plate, wall or polycrystal set-up)")->required();
    c->add_option("--speed", a->speed, "impact speed in m/s (replaces geometry.impact_speed)")->required();
    auto* courant = c->add_option("--courant", a->courants, "Courant numbers of the Courant sweep, at the deck's d "
                                                            "(default 0.2,0.1,0.05; polycrystal: none)");
    auto* diameters = c->add_option("--diameters", a->diameters, "element diameters in um of the diameter sweep, at the "
                                                                 "deck's Courant number (default 18,9,4.5; polycrystal: 9,4.5,2.25)");
    auto* tau = c->add_option("--tau", a->tau, "relaxation time in the diameter sweep (transition decks): scaled "
                                               "(tau = d / v_m), fixed (the deck's tau at its d), both (default)")
                    ->check(CLI::IsMember({"fixed", "scaled", "both"}));
    c->add_option("--format", a->format, "human (aligned tables and notes) or csv (runs on stdout; notes, differences "
                                         "and orders on stderr)")
        ->check(CLI::IsMember({"human", "csv"}));
    c->add_option("--set", a->sets, "override a deck key for every run (repeatable, one key=value each)")
        ->allow_extra_args(false);
    add_max_memory_option(*c);
    c->add_option("--jobs", a->jobs, "runs in parallel (default: the number of hardware threads)");
    a->threads.add_to(*c);
    c->add_flag("--quick", a->quick, "CI sizes: 1500 + 2500 um plates, end_time 0.45 us, snapshots every 25 ns (a "
                                     "polycrystal: 810 um x 135 um to 0.12 us, as poly --quick)");
    c->add_flag("--quiet", a->quiet, "no progress lines on stderr");
    std::vector<CLI::Option*> poly_only = {
        c->add_option("--seeds", a->seeds, "polycrystal: grain seeds per resolution, the deck's seed, +1, ... (default 3)")
            ->check(integer_in(1, 1000)),
        c->add_option("--orders", a->orders, "polycrystal: kinetics orders, e.g. 1,2 (default: the deck's)"),
        c->add_option("--out", a->out, "polycrystal: also write convergence.csv, changes.csv, per_seed.csv, summary.md and "
                                       "one figure per statement to this directory"),
        c->add_flag("--no-png", a->no_png, "polycrystal --out: no figures (no matplotlib needed)"),
    };
    c->callback([a, tau, courant, diameters, poly_only, &state] {
        a->tau_given = tau->count() > 0;
        a->courants_given = courant->count() > 0;
        a->diameters_given = diameters->count() > 0;
        a->poly_only_given.clear();
        for (const auto* o : poly_only)
            if (o->count() > 0) a->poly_only_given.push_back(o->get_name());
        converge_command(*a, state.command_line);
        state.exit_code = 0;
    });
}

} // namespace shockdem::cli
