#pragma once
// Lattice builders (spec §4.1, §5). A Configuration is what a Simulation starts from: particles, box and bonds.
//
// Orientation convention: `angle_deg` is the direction of one bond family measured from +x; the triangular
// lattice repeats every 60 deg. angle 0: a bond along x (close-packed rows along x). angle 30 (= 90): bonds at
// 30, 90, 150 deg, close-packed rows along y: the study's flyer plate (column spacing d cos30, shock
// perpendicular to the rows).
// Mass = rho0 * (sqrt3/2) d^2 * h, the lattice cell area (spec §5), not the disc area.
#include "dem/box.hpp"
#include "dem/pairs.hpp"
#include "dem/particles.hpp"

#include <cstdint>

namespace shockdem::dem {

struct Configuration {
    Particles particles;
    Box box;
    BondList bonds;           // i, j and reference vectors; damping is filled by the Simulation
    double diameter = 0.0;    // nominal element diameter d [m] (time step, neighbour cells)
    double thickness = 0.0;   // h [m]
    double density = 0.0;     // rho0 of the initial phase [kg/m^3]
};

// A rectangle [x0, x0 + length) x [y0, y0 + height) filled with a perfect triangular lattice.
struct LatticeRectangle {
    double x0 = 0.0, y0 = 0.0;
    double length = 0.0, height = 0.0;  // [m]
    double diameter = 0.0;              // d [m]
    double angle_deg = 30.0;
    std::int32_t body = 0, grain = 0;
    double vx = 0.0, vy = 0.0;          // initial velocity [m/s]
    double temperature_K = 300.0;
    // Angle-30 lattices shift the rows of every other column by d/2; parity 1 starts with a shifted column, so
    // a rectangle placed column_spacing * n further along continues another one's lattice (odd n).
    int column_parity = 0;
};

// Starts an empty configuration: box periodic in y over [y_lo, y_hi) (or not), given d, h and rho0.
Configuration empty_configuration(double y_lo, double y_hi, bool periodic_y, double diameter, double thickness,
                                  double density);

// Adds the lattice sites of `r` to `c`. With a periodic box whose height equals r.height, the lattice must
// tile the period: angle 0 needs height = n sqrt3 d, angle 30 needs height = n d (else InputError).
// Angle 30: columns at x0 + (k + 1/2) d cos30, k < floor(length / (d cos30)), rows at y0 + (l + 1/4 + shift) d.
// Angle 0: rows at y0 + (l + 1/2) d sqrt3/2, sites at x0 + (k + 1/2 + shift) d inside the length.
// Other angles (not periodic-compatible): the lattice through the rectangle's centre, sites inside it.
// Returns the number of sites added.
std::size_t add_lattice_rectangle(Configuration& c, const LatticeRectangle& r);

// Forms bonds between every pair of one body closer than (r_i + r_j)(1 + tolerance), using a cell list and
// periodic images in y; fills BondList i, j, ref_dx, ref_dy (sorted by i, j). Replaces existing bonds.
// across_bodies: also bond touching elements of different bodies (the flyer plate's bonded interface).
void form_bonds(Configuration& c, double tolerance = 1e-6, bool across_bodies = false);

// The study's flyer-plate set-up (spec §4.1): flyer [0, flyer_length) moving at +impact_speed in x, target
// [flyer_length, flyer_length + target_length) at rest, both `width` high, periodic in y, free in x,
// lattice angle 30 (rows along y). The target continues the flyer's lattice (one column spacing apart), so the
// interface pairs sit at their rest length: in contact but force-free. Bodies: flyer 0, target 1.
// bonded_interface: those interface pairs are bonds from the start (a welded interface, deck `geometry.interface =
// "bonded"`; docs/mechanics.md "Bonded interface") instead of contacts (the study's set-up, the default).
// Defaults: 6400 um x 27 um each, d = 9 um, 821 columns x 3 rows = 2463 elements per plate.
struct FlyerPlateParams {
    double flyer_length = 6400e-6;
    double target_length = 6400e-6;
    double width = 27e-6;
    double diameter = 9e-6;
    double angle_deg = 30.0;
    double impact_speed = 500.0;  // [m/s]
    double thickness = 0.0;       // h; 0 means h = d (spec §1 default)
    double density = 0.0;         // rho0 [kg/m^3], required
    double temperature_K = 300.0;
    bool bonded_interface = false;
};
Configuration build_flyer_plate(const FlyerPlateParams& p);

// The rigid-wall set-up (spec §4.2 without grains): one body [wall_gap, wall_gap + length) moving at
// -impact_speed toward a wall at x = 0 on the left, free on the right, periodic in y. wall_gap is the distance
// from the wall to the first column's centre (default d/2: touching a mirror wall at rest).
struct WallImpactParams {
    double length = 6400e-6;
    double width = 27e-6;
    double diameter = 9e-6;
    double angle_deg = 30.0;
    double impact_speed = 500.0;  // moving left at this speed [m/s]
    double wall_gap = 0.0;        // 0 means d/2
    double thickness = 0.0;       // 0 means h = d
    double density = 0.0;
    double temperature_K = 300.0;
};
Configuration build_wall_impact(const WallImpactParams& p);

// Number of columns / rows the builders produce for a rectangle (for sizing and messages).
struct LatticeCounts { std::size_t columns = 0, rows = 0; };
LatticeCounts lattice_counts(double length, double height, double diameter, double angle_deg);

} // namespace shockdem::dem
