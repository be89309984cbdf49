#pragma once
// Whether a measured shock (analysis/hugoniot.hpp) is a Hugoniot row a user can use, and if not, why. Three
// independent tests, each a physical statement, none a tuned threshold on the analysis itself:
//  1. The particle velocity behind all waves is the one momentum conservation of the impact fixes: v/2 for the
//     symmetric flyer plate (same material, free rear faces), v for a body stopped by a rigid wall; within 0.5 %
//     (issue 18: a plateau off by more is not the final state, e.g. still transforming behind the last front).
//  2. Each wave's plateau satisfies the Rankine-Hugoniot mass and momentum jumps from the plateau ahead of it
//     within 2 % of the jump (steady waves give < 0.2 % in the study's range, docs/results/flyer; a plateau that
//     breaks up misses by 2-800 %).
//  3. The lattice can hold each plateau: the perfect lattice of the deck's law and orientation, strained to the
//     plateau's V/V0 at its lambda with the periodic width fixed, has no unstable lattice wave
//     (dem/lattice_stability.hpp). The study's lattice loses stability at V/V0 ~ 0.74 (~ 60 GPa, >= 3000 m/s):
//     beyond it the plateau breaks up (docs/mechanics.md, "Lattice stability").
// Polycrystal decks are not screened (their plateaus are not one lattice); piston decks skip test 1; decks with
// plastic relaxation skip test 3 (the limit is the elastic lattice's).
#include "analysis/hugoniot.hpp"
#include "io/deck.hpp"

#include <string>
#include <vector>

namespace shockdem::run {

struct ShockVerdict {
    std::string refused;  // empty: a usable row; else one sentence naming what failed, with the numbers
    double expected_up_m_s = 0.0;  // test 1's value (0 where it does not apply)
    double stability_limit_v_over_v0 = 0.0;  // test 3: where the final plateau's lattice loses stability (0: never)
};

ShockVerdict judge_shock(const io::Deck& deck, const analysis::ShockMeasurement& m);

// Across rows: along a Hugoniot sigma_xx rises and V/V0 falls with the impact speed, so two rows out of that order
// cannot both be states of the material. One line per neighbouring pair (in speed order) that breaks it.
struct HugoniotPoint {
    double speed_m_s, sigma_xx_Pa, v_over_v0;
};
std::vector<std::string> hugoniot_order_violations(std::vector<HugoniotPoint> rows);

} // namespace shockdem::run
