#include "verification/poly/poly_models.hpp"

#include "io/deck.hpp"
#include "run/build_simulation.hpp"

#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <memory>
#include <thread>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::verification::poly {

std::string deck_path(const std::string& name) {
    return (std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "cases" / (name + ".toml")).string();
}

dem::PolycrystalParams builder_params(const std::string& name, bool quick, const std::vector<std::string>& extra) {
    std::vector<std::string> sets = quick ? run::quick_poly_overrides() : std::vector<std::string>{};
    sets.insert(sets.end(), extra.begin(), extra.end());
    return run::polycrystal_params(io::load_deck(deck_path(name), sets));
}

const run::PolyStudy& study(const std::string& name, double speed, unsigned seeds, const std::vector<int>& orders,
                            bool quick) {
    static std::map<std::string, std::unique_ptr<run::PolyStudy>> cache;
    const std::string key = fmt::format("{}|{}|{}|{}|{}", name, speed, seeds, orders.size() > 1 ? 12 : orders.front(), quick);
    auto& slot = cache[key];
    if (slot) return *slot;
    run::PolyStudyOptions o;
    o.speed_m_s = speed;
    o.seeds = seeds;
    o.orders = orders;
    o.quick = quick;
    o.jobs = std::max(1u, std::min(2u, std::thread::hardware_concurrency()));
    slot = std::make_unique<run::PolyStudy>(run::run_poly_study(deck_path(name), o));
    return *slot;
}

} // namespace shockdem::verification::poly
