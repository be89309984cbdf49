#include "cli/commands.hpp"

namespace shockdem::cli {

CLI::App& bench_command(CLI::App& app) {
    for (auto* sub : app.get_subcommands([](CLI::App*) { return true; }))
        if (sub->get_name() == "bench") return *sub;
    auto* bench = app.add_subcommand("bench", "benchmarks: throughput of the hot paths, printed as a table (never timed tests)");
    bench->require_subcommand(1);
    return *bench;
}

} // namespace shockdem::cli
