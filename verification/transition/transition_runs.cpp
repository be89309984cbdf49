#include "verification/transition/transition_runs.hpp"

#include "io/deck.hpp"
#include "run/runner.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <memory>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::verification::transition {

std::string flyer_plate_deck() { return (std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "cases" / "flyer_plate.toml").string(); }

const TransitionImpact& impact(double speed, bool quick, const std::vector<std::string>& extra_sets) {
    static std::map<std::vector<std::string>, std::unique_ptr<TransitionImpact>> cache;
    std::vector<std::string> sets = quick ? run::quick_plate_overrides() : std::vector<std::string>{};
    sets.push_back(fmt::format("geometry.impact_speed={} m/s", speed));
    sets.insert(sets.end(), extra_sets.begin(), extra_sets.end());
    auto& slot = cache[sets];
    if (slot) return *slot;
    const io::Deck deck = io::load_deck(flyer_plate_deck(), sets);
    const run::MeasuredRun mr = run::run_and_measure(deck);
    const run::RunResult& r = mr.result;
    auto imp = std::make_unique<TransitionImpact>();
    imp->speed_m_s = speed;
    imp->rho0 = r.rho0_kg_m3;
    imp->m = mr.shock;
    imp->particles = r.particles;
    imp->end_time_s = deck.run.end_time_s;
    imp->initial = r.initial;
    imp->final = r.final;
    imp->impact_kinetic_J = r.initial.kinetic;  // only the flyer moves at t = 0
    imp->transformed_fraction = r.transformed_fraction;
    imp->deck = deck.file;
    slot = std::move(imp);
    return *slot;
}

} // namespace shockdem::verification::transition
