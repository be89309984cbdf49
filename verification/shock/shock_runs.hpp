#pragma once
// Flyer-plate impacts of the shipped deck cases/flyer_alpha.toml (alpha iron, transition off), run in memory
// through the same runner as `shockdem run` and analysed like `shockdem hugoniot`. Results are cached per
// (speed, quick) so the Rankine-Hugoniot and the validation cases share their runs.
#include "analysis/hugoniot.hpp"

#include <vector>

namespace shockdem::verification::shock {

struct Impact {
    double speed_m_s = 0.0;
    analysis::ShockMeasurement m;
    double rho0 = 0.0;
    std::size_t particles = 0;
    double end_time_s = 0.0;
};

// quick: 1.5 mm flyer, 2.5 mm target, 0.45 us; otherwise the study's 6.4 mm plates to 1 us.
const Impact& impact(double speed_m_s, bool quick);
// cases/wall_alpha.toml (a block into a mirror wall) at this speed, as shipped (3.2 mm, 0.5 us).
const Impact& wall_impact(double speed_m_s);

// The speeds the cases run: alpha impacts below 13 GPa.
std::vector<double> rh_speeds(bool quick);

} // namespace shockdem::verification::shock
