#include "numerics/brent_root.hpp"

#include "core/error.hpp"

#include <cmath>
#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>
#include <memory>

namespace shockdem::numerics {

void disable_gsl_abort() {
    static const bool once = [] {
        gsl_set_error_handler_off();
        return true;
    }();
    (void)once;
}

namespace {
double trampoline(double x, void* params) { return (*static_cast<const std::function<double(double)>*>(params))(x); }
} // namespace

std::optional<double> brent_root(const std::function<double(double)>& f, double lo, double hi, RootTolerance tol) {
    disable_gsl_abort();
    const double flo = f(lo);
    const double fhi = f(hi);
    if (!std::isfinite(flo) || !std::isfinite(fhi)) return std::nullopt;
    if (flo == 0.0) return lo;
    if (fhi == 0.0) return hi;
    if ((flo > 0.0) == (fhi > 0.0)) return std::nullopt;

    std::unique_ptr<gsl_root_fsolver, decltype(&gsl_root_fsolver_free)> solver(
        gsl_root_fsolver_alloc(gsl_root_fsolver_brent), &gsl_root_fsolver_free);
    if (!solver) throw SolverError("GSL could not allocate a Brent root solver");
    gsl_function F{&trampoline, const_cast<std::function<double(double)>*>(&f)};
    if (gsl_root_fsolver_set(solver.get(), &F, lo, hi) != GSL_SUCCESS)
        throw SolverError(fmt::format("GSL Brent solver rejected the bracket [{}, {}]", lo, hi));
    for (int i = 0; i < tol.max_iterations; ++i) {
        const int status = gsl_root_fsolver_iterate(solver.get());
        if (status != GSL_SUCCESS)
            throw SolverError(fmt::format("GSL Brent iteration failed: {}", gsl_strerror(status)));
        const double a = gsl_root_fsolver_x_lower(solver.get());
        const double b = gsl_root_fsolver_x_upper(solver.get());
        if (gsl_root_test_interval(a, b, tol.abs, tol.rel) == GSL_SUCCESS) return gsl_root_fsolver_root(solver.get());
    }
    throw SolverError(fmt::format("GSL Brent solver did not converge in {} iterations in [{}, {}]", tol.max_iterations,
                                  lo, hi));
}

} // namespace shockdem::numerics
