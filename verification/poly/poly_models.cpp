#include "verification/poly/poly_models.hpp"

#include "io/deck.hpp"
#include "run/build_simulation.hpp"

#include <algorithm>
#include <filesystem>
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

run::PolyStudy study(const std::string& name, double speed, unsigned seeds, const std::vector<int>& orders, bool quick,
                     std::function<void(const run::PolyCase&)> on_case_done) {
    run::PolyStudyOptions o;
    o.speed_m_s = speed;
    o.seeds = seeds;
    o.orders = orders;
    o.quick = quick;
    o.analysis.stop_at_free_end = true;  // the statements use no snapshot from there on
    o.jobs = std::max(1u, std::thread::hardware_concurrency());  // inside verify, the task pool's workers bound it
    if (on_case_done)
        o.on_case_done = [f = std::move(on_case_done)](const run::PolyCase& c, std::size_t, std::size_t) { f(c); };
    return run::run_poly_study(deck_path(name), o);
}

} // namespace shockdem::verification::poly
