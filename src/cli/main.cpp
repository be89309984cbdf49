// shockdem: one binary, subcommands. main() owns error reporting: every failure is one line on stderr and an
// exit code (2 for bad input, 1 for a failed computation), never a stack trace or an abort.
#include "cli/commands.hpp"
#include "core/error.hpp"

#include <iostream>

int main(int argc, char** argv) {
    CLI::App app{"shockdem: discrete-element simulation of shock-induced solid-solid phase transitions"};
    app.require_subcommand(1);
    shockdem::cli::CliState state;
    shockdem::cli::add_thermo_commands(app, state);
    shockdem::cli::add_verify_command(app, state);
    try {
        // CLI11 reports an unknown command as "A subcommand is required"; name it instead.
        if (argc > 1 && argv[1][0] != '-') {
            bool known = false;
            for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; })) known |= sub->get_name() == argv[1];
            if (!known) {
                std::string names;
                for (const auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
                    names += (names.empty() ? "" : ", ") + sub->get_name();
                throw shockdem::InputError(std::string("unknown command '") + argv[1] + "' (commands: " + names + ")");
            }
        }
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        // CLI11 errors (unknown option, missing value, failed conversion) come without the subcommand's
        // context; keep them to one line.
        std::cerr << "shockdem: " << e.what() << " (see --help)\n";
        return 2;
    } catch (const shockdem::InputError& e) {
        std::cerr << "shockdem: " << e.what() << '\n';
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "shockdem: error: " << e.what() << '\n';
        return 1;
    }
    return state.exit_code;
}
