#include "numerics/brent_root.hpp"

#include "core/error.hpp"

#include <cmath>
#include <limits>
#include <fmt/format.h>
#include <gsl/gsl_errno.h>

namespace shockdem::numerics {

void disable_gsl_abort() {
    static const bool once = [] {
        gsl_set_error_handler_off();
        return true;
    }();
    (void)once;
}

BrentSolver::BrentSolver() : s_(gsl_root_fsolver_alloc(gsl_root_fsolver_brent)) {
    disable_gsl_abort();
    if (!s_) throw SolverError("GSL could not allocate a Brent root solver");
}

BrentSolver::Result BrentSolver::refine_gsl(gsl_function& f, double lo, double hi, RootTolerance tol) {
    Result r{lo, hi, lo, false};
    if (gsl_root_fsolver_set(s_.get(), &f, lo, hi) != GSL_SUCCESS) return r;
    for (int i = 0; i < tol.max_iterations; ++i) {
        if (gsl_root_fsolver_iterate(s_.get()) != GSL_SUCCESS) break;
        r.lo = gsl_root_fsolver_x_lower(s_.get());
        r.hi = gsl_root_fsolver_x_upper(s_.get());
        r.root = gsl_root_fsolver_root(s_.get());
        if (gsl_root_test_interval(r.lo, r.hi, tol.abs, tol.rel) == GSL_SUCCESS) {
            r.converged = true;
            return r;
        }
    }
    r.hi = gsl_root_fsolver_x_upper(s_.get());
    return r;
}

std::optional<double> brent_root(const std::function<double(double)>& f, double lo, double hi, RootTolerance tol) {
    const double flo = f(lo);
    const double fhi = f(hi);
    if (!std::isfinite(flo) || !std::isfinite(fhi)) return std::nullopt;
    if (flo == 0.0) return lo;
    if (fhi == 0.0) return hi;
    if ((flo > 0.0) == (fhi > 0.0)) return std::nullopt;
    BrentSolver s;
    const auto r = s.refine(f, lo, hi, tol);
    if (!r.converged)
        throw SolverError(fmt::format("GSL Brent solver did not converge in {} iterations in [{}, {}]", tol.max_iterations,
                                      lo, hi));
    return r.root;
}

double brent_root_or_nan(const std::function<double(double)>& f, double lo, double hi, RootTolerance tol) {
    try {
        const auto r = brent_root(f, lo, hi, tol);
        return r ? *r : std::numeric_limits<double>::quiet_NaN();
    } catch (const SolverError&) {
        return std::numeric_limits<double>::quiet_NaN();
    }
}

} // namespace shockdem::numerics
