#include "verification/shock/shock_runs.hpp"

#include "run/runner.hpp"

namespace shockdem::verification::shock {

std::vector<double> rh_speeds(bool quick) {
    // sigma_xx ~ rho0 Us v/2: 3.7, 7.7 and 11.8 GPa, all below the 13 GPa alpha -> epsilon transition.
    if (quick) return {200.0, 600.0};
    return {200.0, 400.0, 600.0};
}

const Impact& impact(double speed, bool quick) {
    return cached_impact("flyer_alpha.toml", speed, quick ? run::quick_plate_overrides() : std::vector<std::string>{});
}

const Impact& wall_impact(double speed) { return cached_impact("wall_alpha.toml", speed, {}); }

} // namespace shockdem::verification::shock
