#include "verification/impact_runs.hpp"

#include "io/deck.hpp"
#include "run/runner.hpp"
#include "verification/run_cache.hpp"

#include <filesystem>
#include <fmt/format.h>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::verification {

std::string shipped_deck(const std::string& deck_name) {
    return (std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "cases" / deck_name).string();
}

const CachedImpact& cached_impact(const std::string& deck_name, double speed, const std::vector<std::string>& extra) {
    static RunCache<std::vector<std::string>, CachedImpact> cache;
    std::vector<std::string> key{deck_name};
    key.insert(key.end(), extra.begin(), extra.end());
    key.push_back(fmt::format("geometry.impact_speed={} m/s", speed));
    return cache.get(key, [&] {
        const io::Deck deck = io::load_deck(shipped_deck(deck_name), {key.begin() + 1, key.end()});
        const run::MeasuredRun mr = run::run_and_measure(deck);
        const run::RunResult& r = mr.result;
        CachedImpact imp;
        imp.speed_m_s = speed;
        imp.rho0 = r.rho0_kg_m3;
        imp.m = mr.shock;
        imp.particles = r.particles;
        imp.end_time_s = deck.run.end_time_s;
        imp.initial = r.initial;
        imp.final = r.final;
        imp.impact_kinetic_J = r.initial.kinetic;
        imp.transformed_fraction = r.transformed_fraction;
        imp.deck = deck.file;
        imp.surface = r.surface;
        return imp;
    });
}

} // namespace shockdem::verification
