#pragma once
// Flyer-plate impacts of the shipped deck cases/flyer_plate.toml (the study's plates, alpha -> epsilon transition
// on), run in memory through the same runner as `shockdem run` and analysed like `shockdem hugoniot`. Cached per
// (speed, quick) so the transition cases share their runs.
#include "analysis/hugoniot.hpp"
#include "dem/diagnostics.hpp"

#include <string>
#include <vector>

namespace shockdem::verification::transition {

struct TransitionImpact {
    double speed_m_s = 0.0;
    analysis::ShockMeasurement m;
    double rho0 = 0.0;
    std::size_t particles = 0;
    double end_time_s = 0.0;
    dem::Totals initial, final;
    double impact_kinetic_J = 0.0;   // the flyer's kinetic energy at impact
    double transformed_fraction = 0.0;
    std::string deck;                // the deck file run
};

// quick: 1.5 mm flyer, 2.5 mm target, 0.45 us; otherwise the study's 6.4 mm plates to 1 us. extra_sets: more deck
// overrides (KEY=VALUE, as `--set`), part of the cache key.
const TransitionImpact& impact(double speed_m_s, bool quick, const std::vector<std::string>& extra_sets = {});

std::string flyer_plate_deck();

} // namespace shockdem::verification::transition
