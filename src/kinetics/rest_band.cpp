// The rest band of an element at rest (kinetics_engine.hpp, "Rest band"): the box of pressures and dT_irr in which
// its branch cannot change, so its steps need no dG at all.
//
// For a window dT_irr in [dT_lo, dT_hi] around the element's dT, with half-width w and centre dT_c, the band is
// solved at dT_c with each threshold moved inwards by L w, L a bound of |d dG/dT| at fixed p
// (ElementModel::dG_dT_bound over the band's pressures and kBandTemperatureMin_K .. kBandTemperatureMax_K): since
// T = T_r(p, lambda) + dT_irr, |dG(p, dT) - dG(p, dT_c)| <= L |dT - dT_c| <= L w on the window, so dG stays strictly
// between the thresholds on the whole box. An unheated element's window has no width: the band is the exact one.
#include "kinetics/kinetics_engine.hpp"

#include <cmath>

namespace shockdem::kinetics {
namespace {

// Band edges are solved to 1e-12 relative (~0.01 Pa at 10 GPa) and then moved inwards by 1e-9 relative + 1 Pa,
// so the band is always inside the true one: an element the band calls "at rest" is at rest. Near an edge the
// element simply takes the slower paths, whose root finding locates the switch.
constexpr double kBandRelTol = 1.0e-12;
constexpr double kBandMarginRel = 1.0e-9;
constexpr double kBandMarginAbs_Pa = 1.0;

} // namespace

double KineticsEngine::solve_threshold(numerics::BrentSolver& brent, double lambda, double dT, double dG_target,
                                       double lo, double hi, bool& found) const {
    const auto residual = [&](double p) { return model_.driving_force(p, lambda, dT) - dG_target; };
    found = false;
    const double flo = residual(lo), fhi = residual(hi);
    if (!std::isfinite(flo) || !std::isfinite(fhi) || (flo > 0.0) == (fhi > 0.0)) return 0.0;
    if (flo == 0.0 || fhi == 0.0) {
        found = true;
        return flo == 0.0 ? lo : hi;
    }
    const auto r = brent.refine(residual, lo, hi, {kBandMarginAbs_Pa * 1e-3, kBandRelTol, 200});
    found = r.converged;
    return r.converged ? r.root : 0.0;
}

// dG(p, T_r(p, lambda) + dT) increases with p between kRestBandFloor_Pa and the bracket top (tested in tests/kinetics),
// so each threshold is crossed at one pressure. A threshold that cannot be bracketed leaves that side open up to the
// bracket end; outside the bracket the element takes the slower paths, which check the EOS domain.
KineticsEngine::Band KineticsEngine::rest_band(numerics::BrentSolver& brent, Branch b, double lambda, double dT,
                                               double back, double ahead, double p_inside) const {
    const auto inward = [](double p_edge, bool lower) {
        const double m = kBandMarginRel * std::abs(p_edge) + kBandMarginAbs_Pa;
        return lower ? p_edge + m : p_edge - m;
    };
    if (!(p_inside > p_search_lo_ && p_inside < p_search_hi_)) return kNoBand;
    const double dT_lo = dT - back, dT_hi = dT + ahead;
    const double w = 0.5 * (back + ahead), dT_c = 0.5 * (dT_lo + dT_hi);
    const double margin = dG_dT_bound_ * w;  // 0 for an unheated element: the exact band
    // The window's temperatures must lie where the bound holds: T_r increases with p above the band floor, so the
    // box's coldest and hottest corners are at its pressure ends (checked once the edges are known).
    const auto inside_T = [&](double p, double dT_end, bool cold) {
        const double T = model_.temperature(p, lambda, dT_end);
        return cold ? T >= kBandTemperatureMin_K : T <= kBandTemperatureMax_K;
    };
    // The element itself must be inside the tightened thresholds, else the band would start on the wrong side.
    const double f_inside = model_.driving_force(p_inside, lambda, dT_c);
    const double up = b == Branch::Frozen ? model_.dG_forward() - margin : model_.dG_reverse() - margin;  // upper edge's
    const double down = b == Branch::Frozen ? model_.dG_reverse() + margin : model_.dG_forward() + margin;  // lower edge's
    const bool has_upper = b == Branch::Frozen || b == Branch::Reverse;
    const bool has_lower = b == Branch::Frozen || b == Branch::Forward;
    if (!std::isfinite(f_inside) || (has_upper && !(f_inside < up)) || (has_lower && !(f_inside > down))) return kNoBand;
    Band band{p_search_lo_, p_search_hi_, dT_lo, dT_hi};
    bool found = false;
    if (has_upper) {
        // Upper edge: where the element would leave its branch with rising p.
        const double p = solve_threshold(brent, lambda, dT_c, up, p_inside, p_search_hi_, found);
        if (found) band.hi_Pa = inward(p, false);
    }
    if (has_lower) {
        const double p = solve_threshold(brent, lambda, dT_c, down, p_search_lo_, p_inside, found);
        if (found) band.lo_Pa = inward(p, true);
    }
    if (margin > 0.0 && !(inside_T(band.lo_Pa, dT_lo, true) && inside_T(band.hi_Pa, dT_hi, false))) return kNoBand;
    return band;
}

} // namespace shockdem::kinetics
