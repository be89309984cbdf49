#pragma once
// Bracketed scalar root finding with GSL's Brent solver. The one place shockdem talks to gsl_roots.
//  - brent_root(): one root, allocating its workspace (set-up code: boundaries, thresholds, calibration).
//  - BrentSolver: a reusable workspace for hot callers (the kinetics engine's bands and crossing times): no
//    allocation and no std::function per solve; one per thread of use.
#include <functional>
#include <memory>
#include <optional>

#include <gsl/gsl_roots.h>

namespace shockdem::numerics {

struct RootTolerance {
    double abs = 0.0;        // stop when the bracket is narrower than abs + rel * |x|
    double rel = 1.0e-13;
    int max_iterations = 200;
};

// Turns off GSL's abort-on-error handler (idempotent); every GSL caller relies on return codes instead.
void disable_gsl_abort();

class BrentSolver {
public:
    BrentSolver();  // throws SolverError if GSL cannot allocate the workspace

    struct Result {
        double lo = 0.0, hi = 0.0;  // the final bracket
        double root = 0.0;          // GSL's best estimate (inside the bracket)
        bool converged = false;     // the bracket met the tolerance (false: GSL rejected it or gave up)
    };
    // Brent iterations on f over [lo, hi]; f(lo) and f(hi) must be finite and of opposite signs (the caller checks,
    // in its own terms). Never throws: a rejected bracket returns {lo, hi, lo, false}.
    template <class F>
    Result refine(F&& f, double lo, double hi, RootTolerance tol) {
        using Fn = std::remove_reference_t<F>;
        gsl_function g{[](double x, void* c) { return (*static_cast<Fn*>(c))(x); },
                       const_cast<void*>(static_cast<const void*>(&f))};
        return refine_gsl(g, lo, hi, tol);
    }

private:
    Result refine_gsl(gsl_function& f, double lo, double hi, RootTolerance tol);
    struct Free {
        void operator()(gsl_root_fsolver* s) const { gsl_root_fsolver_free(s); }
    };
    std::unique_ptr<gsl_root_fsolver, Free> s_;
};

// Root of f in [lo, hi]. Returns nullopt when f(lo) and f(hi) have the same sign (or either is not finite),
// so the caller can say in its own terms what was not bracketed. Throws SolverError if GSL fails to converge.
std::optional<double> brent_root(const std::function<double(double)>& f, double lo, double hi, RootTolerance tol);
// The same for exception-free callers (the Mie-Grueneisen solves, which answer NaN for a state they cannot solve):
// NaN where brent_root gives no root or throws.
double brent_root_or_nan(const std::function<double(double)>& f, double lo, double hi, RootTolerance tol);

} // namespace shockdem::numerics
