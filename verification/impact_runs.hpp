#pragma once
// One flyer-plate (or wall) impact of a shipped deck, run in memory through the same runner as `shockdem run` and
// analysed like `shockdem hugoniot`, cached per (deck, overrides) so the cases of a suite share their runs, also
// when they run at once. The shock cases (shock/shock_runs.hpp) and the transition cases (transition/transition_runs.hpp) both use it.
#include "analysis/free_surface.hpp"
#include "analysis/hugoniot.hpp"
#include "dem/diagnostics.hpp"

#include <string>
#include <vector>

namespace shockdem::verification {

struct CachedImpact {
    double speed_m_s = 0.0;
    analysis::ShockMeasurement m;
    double rho0 = 0.0;
    std::size_t particles = 0;
    double end_time_s = 0.0;
    dem::Totals initial, final;
    double impact_kinetic_J = 0.0;   // kinetic energy at t = 0 (the flyer's, or the moving block's)
    double transformed_fraction = 0.0;
    std::string deck;                // the deck file run
    std::vector<analysis::FreeSurfaceSample> surface;  // the analysed body's rear free face (run.surface_every)
};

// cases/<deck_name> with `sets` (KEY=VALUE, as --set) and the impact speed; cached on (deck_name, sets, speed):
// run once however many cases ask, also when they ask at the same time (verification/run_cache.hpp).
const CachedImpact& cached_impact(const std::string& deck_name, double speed_m_s, const std::vector<std::string>& sets);

// The path of a shipped deck, cases/<deck_name>.
std::string shipped_deck(const std::string& deck_name);

} // namespace shockdem::verification
