#pragma once
// Bracketed scalar root finding with GSL's Brent solver. The one place shockdem talks to gsl_roots.
#include <functional>
#include <optional>

namespace shockdem::numerics {

struct RootTolerance {
    double abs = 0.0;        // stop when the bracket is narrower than abs + rel * |x|
    double rel = 1.0e-13;
    int max_iterations = 200;
};

// Root of f in [lo, hi]. Returns nullopt when f(lo) and f(hi) have the same sign (or either is not finite),
// so the caller can say in its own terms what was not bracketed. Throws SolverError if GSL fails to converge.
std::optional<double> brent_root(const std::function<double(double)>& f, double lo, double hi, RootTolerance tol);

// Turns off GSL's abort-on-error handler (idempotent); every GSL caller relies on return codes instead.
void disable_gsl_abort();

} // namespace shockdem::numerics
