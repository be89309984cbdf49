// shockdem verify: run the verification suite (verification/), print one row per check, exit 1 on any FAIL.
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "core/error.hpp"
#include "dem/threads.hpp"
#include "io/table.hpp"
#include "io/verification_report.hpp"
#include "numerics/brent_root.hpp"
#include "verification/registry.hpp"

#include <cstdlib>
#include <fmt/format.h>
#include <iostream>


namespace shockdem::cli {
namespace {

struct VerifyArgs {
    bool quick = false;
    bool quiet = false;
    std::string only;
    std::string report_dir;
    std::string format = "human";
    std::string jobs;  // empty: one per core
};

void print_human(const verify::RunSummary& run) {
    io::Table t([] {
        auto c = io::verification_columns();
        c.push_back("note");
        return c;
    }());
    std::vector<std::string> notes;
    for (const auto& c : run.cases)
        for (const auto& r : c.rows) {
            auto cells = io::verification_cells(r);
            if (!r.note.empty()) {
                notes.push_back(r.note);
                cells.push_back(fmt::format("[{}]", notes.size()));
            }
            t.add_row(std::move(cells));
        }
    t.print(std::cout, io::TableFormat::Human);
    std::cout << '\n';
    for (std::size_t i = 0; i < notes.size(); ++i) std::cout << fmt::format("[{}] {}\n", i + 1, notes[i]);
}

void run_verify(const VerifyArgs& a, CliState& state) {
    const auto cases = verification::all_cases();
    verify::RunOptions o;
    o.quick = a.quick;
    o.only = a.only;
    const unsigned jobs = parse_thread_count("--jobs", a.jobs);
    o.jobs = jobs > 0 ? jobs : static_cast<unsigned>(dem::available_cores());
    // Each worker's OpenMP loops get the cores divided among the workers (dem/threads.hpp), so cases running at
    // once never ask for more threads than there are cores.
    o.on_worker_start = [w = o.jobs] { dem::adopt_threads(static_cast<int>(w)); };
    o.progress = a.quiet ? nullptr : &std::cerr;
    numerics::disable_gsl_abort();  // once, before any worker starts: GSL failures come back as return codes
    const auto run = verify::run_cases(cases, o);
    if (run.cases.empty()) throw InputError(fmt::format("--only: no verification case id contains '{}'", a.only));
    if (a.format == "csv") {
        io::verification_csv_table(run).print(std::cout, io::TableFormat::Csv);
    } else {
        print_human(run);
    }
    std::ostream& summary = a.format == "csv" ? std::cerr : std::cout;
    summary << "\nverify: " << run.summary_line() << '\n';
    if (!a.report_dir.empty()) {
        const auto figures = io::write_verification_report(a.report_dir, run);
        if (!figures.empty()) {
            run_python_script("--report", "plot_report.py", {a.report_dir},
                              fmt::format("the CSV, JSON and markdown report is in {} but the figures were not drawn "
                                          "(needs python3-matplotlib)",
                                          a.report_dir));
        }
        summary << fmt::format("report written to {}/report.md\n", a.report_dir);
    }
    state.exit_code = run.failed > 0 ? 1 : 0;
}

} // namespace

void add_verify_command(CLI::App& app, CliState& state) {
    auto args = std::make_shared<VerifyArgs>();
    auto* c = app.add_subcommand("verify", "run the verification suite: one row per check (id, quantity, measured, "
                                           "reference, tolerance, unit, PASS/FAIL/REPORT, basis); exit 1 if any check "
                                           "fails");
    c->add_flag("--quick", args->quick, "smaller sizes for the expensive cases (CI)");
    c->add_option("--only", args->only, "run only cases whose id contains one of these comma-separated patterns");
    c->add_option("--report", args->report_dir, "also write CSV, JSON, figures (PNG) and report.md to this directory");
    c->add_option("--format", args->format, "human (aligned table with numbered notes) or csv")
        ->check(CLI::IsMember({"human", "csv"}));
    c->add_option("--jobs", args->jobs, "cases (and the runs inside them) run at once, costliest first (default: one "
                                        "per core); the table is the same for any value");
    c->add_flag("--quiet", args->quiet, "no progress lines on stderr (case, finished/total, elapsed, ETA)");
    c->callback([args, &state] { run_verify(*args, state); });
}

} // namespace shockdem::cli
