#include "dem/diagnostics.hpp"

#include "core/parallel.hpp"
#include "thermo/mixture.hpp"

#include <cmath>
#include <limits>

namespace shockdem::dem {

void compute_volume_ratio(const Particles& p, const Box& box, const BondList& bonds, std::vector<double>& J) {
    VolumeRatioCalculator c;
    c.compute(p, box, bonds, J);
}

double element_pressure(const BondLawMaterial& m, double J, double lambda) {
    if (!(J > 0.0)) return std::numeric_limits<double>::quiet_NaN();  // an inverted element has no volume
    const double V = J * m.parent.V0_m3_kg;
    if (!m.product || lambda == 0.0) return m.parent.pressure(V);
    return thermo::mixture_pressure(m.parent, *m.product, V, lambda).p_Pa;
}

} // namespace shockdem::dem
