#pragma once
// The polycrystal builder (spec §4.2, issue 9): a rigid-wall specimen [0, length] x [0, width) (periodic in y)
// made of Voronoi grains, each a perfect triangular lattice of diameter d rotated by its grain's angle, with
// grain-boundary gaps filled by smaller discs.
//
//  1. Grains: VoronoiGrains from the seeded generator (voronoi_grains.hpp).
//  2. Lattices: grain k's sites are x_k + n1 a1 + n2 a2 (a1 = d (cos t, sin t), a2 = a1 turned by 60 deg, t the
//     grain's angle); a site is kept if its nearest seed image is k's own (it lies in k's cell) and its disc lies
//     inside 0 <= x - r, x + r <= length.
//  3. Overlaps: across a boundary two sites can be closer than d. Pairs closer than d (1 - gap_tolerance) are
//     resolved by removing the element nearer to its cell boundary (elements taken in increasing distance to
//     the boundary; one that still overlaps a kept element is dropped).
//  4. Fillers: gap_filler.hpp with r_min = filler_ratio d / 2 and r_max = d / 2, the x ends counting as walls.
//     Each filler takes the grain of the cell its centre lies in.
//  5. Bonds: every pair (same body) with l <= (r_i + r_j)(1 + gap_tolerance): inside grains (exactly at rest),
//     across boundaries and to fillers, at their initial strain l / (r_i + r_j) - 1 in [-tol, +tol]. The bond law
//     is scale free (F = h l0 phi(l / l0), bond_law.hpp), so a pair of unequal radii uses the table at its own
//     rest length l0 = r_i + r_j: the same stress-strain curve for every size. Under uniaxial compression
//     a = V / V0 along x a bond at angle t to x has s = sqrt(a^2 cos^2 t + sin^2 t) >= a, so the table's range
//     s >= 0.55 serves every grain orientation down to V / V0 = 0.55 (spec §5).
//  6. Masses: rho0 x power-cell area x h (power_cells.hpp): the hexagon (sqrt3/2) d^2 inside a grain, smaller and
//     larger cells along boundaries and fillers; the cells tile the rectangle, so the total mass is
//     rho0 length width h exactly.
//  7. Flags: an element is a grain-boundary element if it is a filler, or is bonded to a filler or to an element
//     of another grain.
//  8. Repair: an element whose bond directions do not span the plane (fewer than two bonds, or the eigenvalue
//     ratio of sum n n^T below 0.1) has no well-conditioned deformation gradient, so no usable J and pressure
//     for the transition; it is removed and the hole refilled (steps 4-7 again), up to three passes.
// Wall layer: the first `wall_layer_columns` columns (x < (n - 1/2) d cos30 + d/2) are a perfect lattice in the
// flyer orientation (rows along y, the first column d/2 from the wall), grain id = number of grains, so the mirror
// wall meets a regular surface: irregular boundary packings (fillers) against the wall collapse under the
// impact stress there (their bond-based J fell to ~0.1 and the kinetics failed); the grains start behind it.
// One grain (count = 1) is the single crystal: a lattice rectangle exactly as build_wall_impact makes it
// (angle 0 or 30, tiling the period, first column d/2 from the wall, masses the lattice cell), no fillers.
// The specimen is body 0 moving at -impact_speed toward the wall at x = 0.
#include "dem/geometry/lattice.hpp"
#include "dem/geometry/voronoi_grains.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::dem {

struct PolycrystalParams {
    double length = 3240e-6;
    double width = 540e-6;
    double diameter = 9e-6;
    std::size_t grains = 94;
    std::uint64_t seed = 1;
    double filler_ratio = 0.5;      // smallest filler diameter / d, in (kMinFillerRatio, 1)
    double gap_tolerance = 0.01;    // bonds and overlaps: |l / (r_i + r_j) - 1| <= tol is touching
    double fixed_angle_deg = -1.0;  // >= 0: every grain at this angle (single-crystal checks)
    std::size_t wall_layer_columns = 3;  // columns of flyer-orientation lattice against the wall (0: none)
    double impact_speed = 0.0;      // the body moves at -impact_speed [m/s]
    double thickness = 0.0;         // h; 0 means d
    double density = 0.0;           // rho0 [kg/m^3], required
    double temperature_K = 300.0;
};

// A perfect triangular lattice's largest hole admits a disc of diameter (2/sqrt3 - 1) d = 0.1547 d: a filler
// ratio at or below it would fill every interstice of the grains' own lattices.
inline constexpr double kMinFillerRatio = 0.15470053837925153;

struct PolycrystalModel {
    Configuration config;
    VoronoiGrains grains;
    // Per element, indexed by the element id (= storage slot at build time).
    std::vector<std::uint8_t> boundary;     // 1: grain-boundary element (item 7)
    std::vector<std::uint8_t> filler;       // 1: a filler disc
    std::vector<double> boundary_distance;  // distance of the centre to its grain's cell boundary [m]
    // Builder statistics.
    std::size_t lattice_elements = 0, fillers = 0, removed_overlaps = 0;
    std::size_t bonds = 0, cross_boundary_bonds = 0;
    std::size_t repaired = 0;       // weakly bonded elements removed (and their holes refilled)
    std::size_t weakly_bonded = 0;  // left after the repair passes (bonds not spanning the plane)
    double largest_overlap = 0.0;       // max over touching pairs of 1 - l / (r_i + r_j) (> 0: overlap)
    double largest_remaining_hole = 0.0;  // largest clearance left after filling [m]
    double disc_area = 0.0, box_area = 0.0, cell_area_sum = 0.0;  // [m^2]
};

// Throws InputError for bad parameters: no grains, mean grain size sqrt(length width / grains) below 2 d, filler
// ratio outside (kMinFillerRatio, 1), gap tolerance outside (0, 0.1), a single grain whose lattice does not
// tile the period.
PolycrystalModel build_polycrystal(const PolycrystalParams& p);

// Mean grain size sqrt(area / count) and the count for a mean size (rounded, at least 1).
double mean_grain_size(double length, double width, std::size_t count);
std::size_t grain_count_for_size(double length, double width, double size);

} // namespace shockdem::dem
