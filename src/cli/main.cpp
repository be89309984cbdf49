// shockdem: one binary, subcommands. main() owns error reporting: every failure is one line on stderr and an
// exit code (2 for bad input, 1 for a failed computation), never a stack trace or an abort. Under mpirun / srun
// (ranks/ranks.hpp) every rank runs the command; the ranks meet the same bad input, and rank 0 alone reports it.
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "dem/threads.hpp"
#include "ranks/ranks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <new>
#include <sstream>
#include <thread>

namespace {

std::string subcommand_names(CLI::App& app) {
    std::string names;
    for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
        names += (names.empty() ? "" : ", ") + sub->get_name();
    return names;
}

// CLI11 reports both an unknown and a missing command as "A subcommand is required". Walk the command words
// first and name the problem: "unknown command 'x' for 'shockdem thermo' (choose: point, boundary, threshold)".
void check_command_words(CLI::App& app, int argc, char** argv) {
    for (int i = 1; i < argc; ++i)
        if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h") return;
    CLI::App* cur = &app;
    std::string path = "shockdem";
    std::string first_option;  // an option where a command word was expected (e.g. "shockdem --verbose")
    for (int i = 1; i < argc; ++i) {
        const std::string word = argv[i];
        if (!word.empty() && word[0] == '-' && !subcommand_names(*cur).empty()) first_option = word;
        if (word.empty() || word[0] == '-' || subcommand_names(*cur).empty()) break;
        CLI::App* next = nullptr;
        for (auto* sub : cur->get_subcommands([](CLI::App*) { return true; }))
            if (sub->get_name() == word) next = sub;
        if (!next)
            throw shockdem::InputError("unknown command '" + word + "' for '" + path + "' (choose: " +
                                       subcommand_names(*cur) + ")");
        cur = next;
        path += " " + word;
    }
    if (cur->get_require_subcommand_min() > 0) {
        if (!first_option.empty())
            throw shockdem::InputError(first_option + ": not an option of '" + path + "', which needs a command first: " +
                                       subcommand_names(*cur) + " (see --help)");
        throw shockdem::InputError("'" + path + "' needs a command: " + subcommand_names(*cur) + " (see --help)");
    }
}

// Commands whose runs are spread over MPI ranks (run/distributed_runs.hpp), and `bench mechanics`, whose one simulation
// is decomposed over them (ranks/slab_domain.hpp). Any other command run on several ranks would run the same
// simulation on each: refused.
void check_ranks(int argc, char** argv) {
    // A serial build started as one of several ranks would run the whole command on each of them.
    if (!shockdem::ranks::mpi_built() && shockdem::ranks::launcher_size() > 1)
        throw shockdem::InputError(fmt::format("this shockdem is the serial build (SHOCKDEM_MPI=OFF) but was started as one "
                                               "of {} MPI ranks, each of which would run the whole command: use the MPI "
                                               "build (bash scripts/dev.sh mpi: build-mpi/shockdem, docs/mpi.md)",
                                               shockdem::ranks::launcher_size()));
    if (!shockdem::ranks::distributed()) return;
    for (int i = 1; i < argc; ++i) {
        const std::string word = argv[i];
        if (word.empty() || word[0] == '-') continue;
        if (word == "hugoniot" || word == "ramp" || word == "poly" || word == "converge") return;
        std::string next;  // a sub-command's own word
        for (int k = i + 1; k < argc && next.empty(); ++k)
            if (argv[k][0] != '-') next = argv[k];
        if (word == "run" || (word == "bench" && (next == "mechanics" || next == "coupled")))
            return;  // one simulation decomposed over the ranks
        throw shockdem::InputError(fmt::format("'{}' runs on one rank (only run, 'bench mechanics' and 'bench coupled "
                                               "--steps' decompose a simulation over MPI ranks so far): start it without mpirun or with -n 1; hugoniot, "
                                               "ramp, poly and converge spread their runs over {} ranks (docs/mpi.md)",
                                               word == "bench" && !next.empty() ? "bench " + next : word,
                                               shockdem::ranks::size()));
    }
}

// The error line of a failed command: once per launch (rank 0's; the other ranks met the same error or wait on rank 0).
std::ostream& error_stream() {
    static std::ostringstream discard;
    return shockdem::ranks::rank() == 0 ? std::cerr : discard;
}

} // namespace

int main(int argc, char** argv) {
    shockdem::ranks::Session mpi(argc, argv);
    // Ranks started without a core each (mpirun --bind-to none, or more ranks than the launcher binds) share the
    // machine's cores: each takes its part, so --jobs and --threads defaults never oversubscribe.
    if (const int local = shockdem::ranks::ranks_on_this_node(); local > 1 &&
        shockdem::dem::available_cores() >= static_cast<int>(std::thread::hardware_concurrency()))
        shockdem::dem::set_core_share(std::max(1, shockdem::dem::available_cores() / local));
    CLI::App app{"shockdem: discrete-element simulation of shock-induced solid-solid phase transitions"};
    app.require_subcommand(1);
    // A flag takes no value: `--memory=3` is an error (CLI11 would read it as true), `--memory=true` the flag itself.
    // Subcommands inherit the option defaults, so this holds for every flag of every command.
    app.option_defaults()->disable_flag_override();
    shockdem::cli::CliState state;
    for (int i = 0; i < argc; ++i) {
        const std::string w = argv[i];
        const bool quote = w.empty() || w.find_first_of(" \t'\"$\\") != std::string::npos;
        state.command_line += (i ? " " : "") + (quote ? "'" + w + "'" : w);
    }
    shockdem::cli::add_thermo_commands(app, state);
    shockdem::cli::add_verify_command(app, state);
    shockdem::cli::add_run_command(app, state);
    shockdem::cli::add_hugoniot_command(app, state);
    shockdem::cli::add_converge_command(app, state);
    shockdem::cli::add_bench_thermo_command(app, state);
    shockdem::cli::add_element_command(app, state);
    shockdem::cli::add_ramp_command(app, state);
    shockdem::cli::add_bench_kinetics_command(app, state);
    shockdem::cli::add_bench_mechanics_command(app, state);
    shockdem::cli::add_bench_coupled_command(app, state);
    shockdem::cli::add_export_lammps_command(app, state);
    shockdem::cli::add_build_command(app, state);
    shockdem::cli::add_poly_command(app, state);
    try {
        check_command_words(app, argc, argv);
        check_ranks(argc, argv);
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return shockdem::ranks::rank() == 0 ? app.exit(e) : 0;  // under mpirun: once, from rank 0
    } catch (const CLI::CallForAllHelp& e) {
        return shockdem::ranks::rank() == 0 ? app.exit(e) : 0;
    } catch (const CLI::ParseError& e) {
        // CLI11 errors (unknown option, missing value, failed conversion) come without the subcommand's
        // context; keep them to one line.
        error_stream() << "shockdem: " << e.what() << " (see --help)\n";
        return 2;
    } catch (const shockdem::Interrupted& e) {
        error_stream() << "shockdem: " << e.what() << '\n';
        return 128 + e.signal_number;
    } catch (const shockdem::InputError& e) {
        error_stream() << "shockdem: " << e.what() << '\n';
        return 2;
    } catch (const std::bad_alloc&) {
        error_stream() << "shockdem: error: out of memory (the run is larger than this machine; see --max-memory)\n";
        return 1;
    } catch (const std::exception& e) {
        error_stream() << "shockdem: error: " << e.what() << '\n';
        return 1;
    }
    return state.exit_code;
}
