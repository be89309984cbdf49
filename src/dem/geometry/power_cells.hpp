#pragma once
// Element cell areas for unequal discs (spec §5: mass = rho0 x cell area x h, fillers from their own cells).
// The cell of disc i is its power (Laguerre) cell: the points q with |q - x_i|^2 - r_i^2 <= |q - x_j|^2 - r_j^2 for
// every j. For equal radii that is the Voronoi cell (in a perfect triangular lattice the hexagon of area
// (sqrt3/2) d^2); with unequal radii the boundary between two touching discs passes through their contact point,
// so a small filler gets a small cell. The cells tile the region exactly, so their areas sum to its area (mass
// conservation, checked by the builder's verification).
#include "dem/box.hpp"
#include "dem/particles.hpp"

#include <vector>

namespace shockdem::dem {

// Power-cell areas of every element, clipped to x in [x_lo, x_hi] (periodic in y through `box`). Each cell is
// built by clipping a square of half-size `reach` around the element with the power bisectors of every element
// closer than 2 reach, in a fixed order (a bisector beyond every vertex of the polygon so far is skipped: it would
// leave it as it is); `reach` must exceed the largest distance from an element to a point of its cell
// (twice the diameter is ample when no hole is larger than an element). Throws SolverError if a cell touches
// its starting square (reach too small).
std::vector<double> power_cell_areas(const Particles& p, const Box& box, double x_lo, double x_hi, double reach);

} // namespace shockdem::dem
