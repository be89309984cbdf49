#pragma once
// The simulation box: periodic in y with period Ly = y_hi - y_lo, open (free) in x. Positions are kept wrapped
// into [y_lo, y_hi). Walls and pistons on the x sides are boundaries (boundaries.hpp), not part of the box.
#include <cmath>

namespace shockdem::dem {

struct Box {
    double y_lo = 0.0;
    double y_hi = 0.0;
    bool periodic_y = true;

    double Ly() const { return y_hi - y_lo; }

    // Wrap into [y_lo, y_hi); positions move much less than Ly per step, so one correction suffices.
    double wrap_y(double y) const {
        if (!periodic_y) return y;
        const double L = Ly();
        if (y >= y_hi) y -= L;
        else if (y < y_lo) y += L;
        if (y >= y_hi || y < y_lo) y = y_lo + (y - y_lo) - L * std::floor((y - y_lo) / L);  // far outside: rare
        return y;
    }
    // Minimum image of a y separation of two wrapped positions (|dy| < Ly).
    double min_image_dy(double dy) const {
        if (!periodic_y) return dy;
        const double L = Ly();
        if (dy > 0.5 * L) dy -= L;
        else if (dy < -0.5 * L) dy += L;
        return dy;
    }
};

} // namespace shockdem::dem
