#pragma once
// Fills the holes a set of discs leaves (grain-boundary gaps, spec §4.2) with smaller discs: while some point of
// the strip [0, length] x [0, width) (periodic in y) is farther than r_min from every disc surface and from both
// x ends, a disc is placed where that clearance is largest (at most `r_max`), touching the discs around it.
//
// Search: clearance c(q) = min(min_j |q - x_j| - r_j, q_x, length - q_x) on a grid of spacing r_min / 2; c is
// 1-Lipschitz, so every hole whose largest inscribed disc has radius >= r_min has a grid point with
// c >= r_min (1 - 1/(2 sqrt2)); those candidates are taken largest first (re-evaluated lazily as discs are
// added), and each is moved to the local maximum of c: a compass search, then Newton on the three nearest
// constraints (the disc tangent to three neighbours, Apollonius' problem), kept only if it does not cut
// another disc. The result: no hole admitting a disc of radius r_min remains (up to the grid's guarantee above).
#include <cstddef>
#include <vector>

namespace shockdem::dem {

struct Disc { double x, y, r; };

struct GapFillResult {
    std::vector<Disc> fillers;      // in placement order
    double largest_remaining = 0.0;  // largest clearance left on the search grid after filling [m]
    std::size_t candidates = 0;     // grid points examined as candidates
};

GapFillResult fill_gaps(const std::vector<Disc>& discs, double length, double width, double r_min, double r_max);

// Largest clearance c(q) over a grid of spacing `spacing` (for checks: the holes left).
double largest_clearance(const std::vector<Disc>& discs, double length, double width, double spacing, double cap);

} // namespace shockdem::dem
