#include "verification/transition/transition_runs.hpp"

#include "run/runner.hpp"

namespace shockdem::verification::transition {

std::string flyer_plate_deck() { return shipped_deck("flyer_plate.toml"); }

const TransitionImpact& impact(double speed, bool quick, const std::vector<std::string>& extra_sets) {
    std::vector<std::string> sets = quick ? run::quick_plate_overrides() : std::vector<std::string>{};
    sets.insert(sets.end(), extra_sets.begin(), extra_sets.end());
    return cached_impact("flyer_plate.toml", speed, sets);
}

} // namespace shockdem::verification::transition
