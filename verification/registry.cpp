#include "verification/registry.hpp"

namespace shockdem::verification {

std::vector<verify::Case> all_cases() {
    std::vector<verify::Case> out;
    add_thermo_reference_enthalpy_cases(out);
    add_thermo_phase_boundary_cases(out);
    add_thermo_threshold_cases(out);
    return out;
}

} // namespace shockdem::verification
