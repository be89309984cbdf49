// transition.restart: with the transition on, N + M steps == N steps, checkpoint, restart, M steps, bit for bit.
// CVODE's internal history cannot be saved, so every checkpoint step is a solver restart point in the continuous
// run too (coupling/transition_coupling.hpp); the checkpoint holds lambda, dT_irr, branch, rest bands, the last
// pressure given to the kinetics, radii and the ledger. The runs write into a scratch directory.
#include "io/deck.hpp"
#include "io/hdf5_file.hpp"
#include "run/runner.hpp"
#include "verification/registry.hpp"
#include "verification/transition/transition_runs.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

namespace shockdem::verification {
namespace {

void restart_identity(verify::CaseContext& ctx) {
    const auto dir = std::filesystem::temp_directory_path() / fmt::format("shockdem_verify_restart_{}", ::getpid());
    std::filesystem::remove_all(dir);
    // 1000 m/s (two waves, transforming elements with live solvers at the checkpoint), 200 um / 400 um plates.
    // dt = 0.196 ns: 20 ns = 102 steps, 40 ns = 204; checkpoint_every = 51 makes step 102 a restart point.
    std::vector<std::string> sets = {"geometry.flyer_length=200um", "geometry.target_length=400um",
                                     "geometry.impact_speed=1000m/s", "run.snapshot_interval=10ns",
                                     "run.checkpoint_every=51"};
    auto deck_to = [&](const char* end) {
        auto s = sets;
        s.push_back(std::string("run.end_time=") + end);
        return io::load_deck(transition::flyer_plate_deck(), s);
    };
    run::RunOptions a, b;
    a.quiet = b.quiet = true;
    a.out_dir = dir / "continuous";
    b.out_dir = dir / "restarted";
    const auto ra = run::run_deck(deck_to("40ns"), a);
    run::run_deck(deck_to("20ns"), b);
    b.restart_from = b.out_dir / "checkpoint.h5";
    const auto rb = run::run_deck(deck_to("40ns"), b);
    const auto fa = io::h5::File::open_read(a.out_dir / "checkpoint.h5");
    const auto fb = io::h5::File::open_read(b.out_dir / "checkpoint.h5");
    const auto names = fa.datasets();
    double differing = names == fb.datasets() ? 0.0 : 1e9;
    std::string first;
    for (const auto& n : names)
        if (fa.read_bytes(n) != fb.read_bytes(n)) {
            differing += 1.0;
            if (first.empty()) first = n;
        }
    ctx.check(verify::Basis::Consistency, "checkpoint_datasets", "checkpoint datasets that differ: continuous vs restarted at a restart point",
              differing, 0.0, verify::Tolerance::absolute(0.0), "-",
              fmt::format("{} datasets compared byte for byte (particles, bonds, contacts, kinetics, coupling){}; "
                          "epsilon fraction at the end {:.4f}",
                          names.size(), first.empty() ? "" : ", first differing: " + first, ra.transformed_fraction));
    ctx.check(verify::Basis::Consistency, "transformed_fraction", "epsilon mass fraction at the end: restarted vs continuous", rb.transformed_fraction,
              ra.transformed_fraction, verify::Tolerance::absolute(0.0), "-", "bit-identical state gives identical sums");
    std::filesystem::remove_all(dir);
}

} // namespace

void add_transition_restart_cases(std::vector<verify::Case>& out) {
    out.push_back({"transition.restart", "restart with the transition on is bit-identical at a restart point", restart_identity,
                   verify::Cost{.quick_s = 0.12, .full_s = 0.12}});
}

} // namespace shockdem::verification
