#pragma once
// One element through a prescribed piecewise-linear pressure history (the single-element path behind
// `shockdem element` and the kinetics verification cases). It drives the same KineticsEngine the DEM uses,
// with one element, so the single-element and bulk paths are one kernel.
#include "kinetics/kinetics_engine.hpp"

#include <optional>
#include <span>
#include <vector>

namespace shockdem::kinetics {

struct ElementHistoryOptions {
    double diameter_m = 9.0e-6;
    double heating_W_kg = 0.0;     // constant heating power per mass over the whole history
    double dt_s = 0.0;             // mechanical step; 0: (history span)/1000. Steps also end at every knot.
    std::optional<double> lambda0; // initial lambda; default the order's start value (0 or 0.001)
    double dT_irr0_K = 0.0;
    KineticsSettings settings;
};

struct ElementSample {
    double t_s = 0.0, p_Pa = 0.0, T_K = 0.0, dG_J_kg = 0.0, lambda = 0.0, dT_irr_K = 0.0;
    Branch branch = Branch::Frozen;
};

struct ElementHistoryResult {
    std::vector<ElementSample> samples;  // at the start and at the end of every mechanical step
    std::vector<BranchEvent> events;     // switches located by root finding, in time order
    KineticsStats stats;
};

// t_s strictly increasing, at least two points; p linear between them. Throws InputError on a malformed
// history, SolverError on an integrator failure (with the element's state).
ElementHistoryResult integrate_element_history(const ElementModel& model, std::span<const double> t_s,
                                               std::span<const double> p_Pa, const ElementHistoryOptions& options);

} // namespace shockdem::kinetics
