#pragma once
// Boundaries on the x sides (y is periodic through the Box). Free is the default on both sides.
//  - Wall on the left at x = wall.x:
//      Reflecting: an element whose disc crosses the plane (x_i - r_i < x_w) moving left is mirrored back
//        (position reflected about x_w + r_i, v_x reversed): elastic, no force, no energy stored.
//      Mirror: a stiff one-sided bond law: the element interacts, in compression only, with its mirror image
//        across the wall (l = 2 (x_i - x_w), l0 = 2 r_i, same phi, same lambda), i.e. the wall is a symmetry
//        plane of the specimen. Its energy counts as potential energy; its damping uses the element's own mass.
//  - Piston: every element of body `piston.body` moves with the prescribed velocity (vx, vy); forces on those
//    elements do work that is recorded (piston_work) so the energy balance closes.
#include <cstdint>

namespace shockdem::dem {

enum class WallKind { None, Reflecting, Mirror };

struct WallParams {
    WallKind kind = WallKind::None;
    double x = 0.0;  // wall plane [m]
};

struct PistonParams {
    bool enabled = false;
    std::int32_t body = -1;
    double vx = 0.0, vy = 0.0;  // [m/s]
};

} // namespace shockdem::dem
