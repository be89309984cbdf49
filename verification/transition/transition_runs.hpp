#pragma once
// Flyer-plate impacts of the shipped deck cases/flyer_plate.toml (the study's plates, alpha -> epsilon transition
// on), through the shared run cache (verification/impact_runs.hpp), so the transition cases share their runs.
#include "verification/impact_runs.hpp"

#include <string>
#include <vector>

namespace shockdem::verification::transition {

using TransitionImpact = CachedImpact;

// quick: 1.5 mm flyer, 2.5 mm target, 0.45 us; otherwise the study's 6.4 mm plates to 1 us. extra_sets: more deck
// overrides (KEY=VALUE, as `--set`), part of the cache key.
const TransitionImpact& impact(double speed_m_s, bool quick, const std::vector<std::string>& extra_sets = {});

std::string flyer_plate_deck();

} // namespace shockdem::verification::transition
