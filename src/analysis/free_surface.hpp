#pragma once
// The rear free face of the body a shock runs into (issue 19): its velocity history is what a VISAR or PDV records in
// a plate-impact experiment. The face is the body's outermost layer of elements along +x at the start (every element
// of the body within half an element diameter of its largest initial x: one column of the study's rows-along-y
// lattice, the last site of each row of the rows-along-x one, the outermost discs of a polycrystal); the probe reports
// that layer's mass-weighted mean x velocity and mean x position. No file formats: particles in, numbers out.
#include "dem/particles.hpp"

#include <cstdint>
#include <vector>

namespace shockdem::analysis {

struct FreeSurfaceSample {
    double t_s = 0.0;
    double u_m_s = 0.0;  // mass-weighted mean x velocity of the layer
    double x_m = 0.0;    // mean x of the layer
};

class FreeSurfaceProbe {
public:
    FreeSurfaceProbe() = default;
    // The layer of `body` at the particles' current positions (call on the initial configuration); half_width_m:
    // the layer's depth below the largest x (half an element diameter).
    FreeSurfaceProbe(const dem::Particles& p, std::int32_t body, double half_width_m);
    // The layer's state now. The layer is kept as storage slots with their stable ids: SolverError if the ids no
    // longer sit in those slots (the stepper keeps storage order today; a reordering would have to carry the probe).
    FreeSurfaceSample sample(const dem::Particles& p, double t_s) const;
    const std::vector<std::uint32_t>& layer() const { return layer_; }

private:
    std::vector<std::uint32_t> layer_;
    std::vector<std::int64_t> ids_;
};

} // namespace shockdem::analysis
