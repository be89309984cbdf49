#include "verification/shock/shock_runs.hpp"

#include "io/deck.hpp"
#include "run/build_simulation.hpp"
#include "run/runner.hpp"

#include <fmt/format.h>
#include <map>
#include <memory>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::verification::shock {

std::vector<double> rh_speeds(bool quick) {
    // sigma_xx ~ rho0 Us v/2: 3.7, 7.7 and 11.8 GPa, all below the 13 GPa alpha -> epsilon transition.
    if (quick) return {200.0, 600.0};
    return {200.0, 400.0, 600.0};
}

namespace {

std::unique_ptr<Impact> run_impact(const std::string& deck_name, double speed, std::vector<std::string> sets) {
    sets.push_back(fmt::format("geometry.impact_speed={} m/s", speed));
    const io::Deck deck = io::load_deck(std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "cases" / deck_name, sets);
    const run::MeasuredRun mr = run::run_and_measure(deck);
    const run::RunResult& r = mr.result;
    auto imp = std::make_unique<Impact>();
    imp->speed_m_s = speed;
    imp->rho0 = r.rho0_kg_m3;
    imp->m = mr.shock;
    imp->particles = r.particles;
    imp->end_time_s = deck.run.end_time_s;
    return imp;
}

} // namespace

const Impact& impact(double speed, bool quick) {
    static std::map<std::pair<double, bool>, std::unique_ptr<Impact>> cache;
    auto& slot = cache[{speed, quick}];
    if (slot) return *slot;
    slot = run_impact("flyer_alpha.toml", speed, quick ? run::quick_plate_overrides() : std::vector<std::string>{});
    return *slot;
}

const Impact& wall_impact(double speed) {
    static std::map<double, std::unique_ptr<Impact>> cache;
    auto& slot = cache[speed];
    if (!slot) slot = run_impact("wall_alpha.toml", speed, {});
    return *slot;
}

} // namespace shockdem::verification::shock
