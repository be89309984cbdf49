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
// Cost: the grid points certainly below the threshold (within r_j + threshold of a centre) are marked disc by disc
// and never evaluated; the candidates' clearances are lowered as discs are placed, not recomputed; a disc enters a
// clearance's hypot only where its squared distance says it can be the minimum. None of this changes a bit of the
// result (fill_gaps_exhaustive below is the plain search it is tested against).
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

// The same search with none of fill_gaps' pruning: every grid point examined, every clearance from a hypot to every
// disc nearby, from scratch each time. fill_gaps must give its result bit for bit (the tests hold it to that);
// slow, O(grid points x discs nearby) per pass, for small cases.
GapFillResult fill_gaps_exhaustive(const std::vector<Disc>& discs, double length, double width, double r_min, double r_max);

// Largest clearance c(q) over a grid of spacing `spacing` (for checks: the holes left).
double largest_clearance(const std::vector<Disc>& discs, double length, double width, double spacing, double cap);

} // namespace shockdem::dem
