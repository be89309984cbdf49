#pragma once
// Impacts of the shipped alpha decks (transition off): cases/flyer_alpha.toml flyer plates and cases/wall_alpha.toml
// (a block into a mirror wall), through the shared run cache (verification/impact_runs.hpp), so the
// Rankine-Hugoniot and the validation cases share their runs.
#include "verification/impact_runs.hpp"

#include <vector>

namespace shockdem::verification::shock {

using Impact = CachedImpact;

// quick: 1.5 mm flyer, 2.5 mm target, 0.45 us; otherwise the study's 6.4 mm plates to 1 us.
const Impact& impact(double speed_m_s, bool quick);
// cases/wall_alpha.toml at this speed, as shipped (3.2 mm, 0.5 us).
const Impact& wall_impact(double speed_m_s);

// The speeds the cases run: alpha impacts below 13 GPa.
std::vector<double> rh_speeds(bool quick);

} // namespace shockdem::verification::shock
