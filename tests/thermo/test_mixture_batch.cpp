// The batched mixture Newton (thermo/mixture_batch.hpp) against the scalar solve it reproduces: the same bits for
// every lane, over random states of the coupling's range (warm starts near and far from the root, starts below the
// domain, lanes whose iterate leaves the volume table and go back to the scalar code, tails of fewer than eight).
#include "thermo/mixture_batch.hpp"

#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

using namespace shockdem;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

} // namespace

TEST_CASE("the batched mixture Newton gives the scalar solve's bits, lane by lane", "[thermo][mixture][simd]") {
    const thermo::MixturePhase alpha(thermo::ColdCurve::murnaghan(7870.0, 166e9, 4.25));
    const thermo::MixturePhase eps(thermo::ColdCurve::murnaghan(8280.0, 139.6e9, 4.4));
    if (!thermo::mixture_batch_available(alpha, eps)) {
        WARN("this CPU has no AVX-512: nothing to compare");
        return;
    }
    // V(p) of both phases on the coupling's grid (-5 to 100 GPa, 4096 intervals) with dV/dp = -V / K.
    const numerics::HermiteTable<2> table(-5e9, 100e9, 4096, [&](double pr, std::array<double, 2>& v, std::array<double, 2>& d) {
        v = {alpha.volume(pr), eps.volume(pr)};
        d = {-v[0] / alpha.bulk_modulus(pr, v[0]), -v[1] / eps.bulk_modulus(pr, v[1])};
    });
    const auto scalar = [&](double V, double lam, double p0) {
        return thermo::mixture_pressure_newton(alpha, eps, V, lam, p0, thermo::tabulated_volumes(table, alpha, eps));
    };
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> J(0.62, 1.08), lam(1e-6, 1.0 - 1e-6), u(0.0, 1.0);
    const double V0 = alpha.curve.V0_m3_kg;
    const std::size_t n = 1003;  // not a multiple of eight: a tail
    std::vector<double> V(n), L(n), P0(n), out(n);
    std::vector<thermo::MixtureLane> st(n);
    for (std::size_t k = 0; k < n; ++k) {
        V[k] = J(rng) * V0;
        L[k] = lam(rng);
        const double root = thermo::mixture_pressure(alpha, eps, V[k], L[k]).p_Pa;
        const double r = u(rng);
        // warm starts within 1 MPa (the coupling's), within 10 GPa, below the domain, and past the table's top
        P0[k] = r < 0.5 ? root + 2e6 * (u(rng) - 0.5) : r < 0.8 ? root + 2e10 * (u(rng) - 0.5) : r < 0.9 ? -2e12 : 1.2e11;
    }
    thermo::mixture_pressure_batch(alpha, eps, table.view(), n, V.data(), L.data(), P0.data(), out.data(), st.data());
    std::size_t mismatched = 0, converged = 0, to_scalar = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const auto r = scalar(V[k], L[k], P0[k]);
        if (st[k] == thermo::MixtureLane::kScalar) {
            ++to_scalar;  // the caller's scalar solve gives the bits: nothing to compare
            continue;
        }
        converged += st[k] == thermo::MixtureLane::kConverged;
        mismatched += (st[k] == thermo::MixtureLane::kConverged) != r.converged || !same_bits(out[k], r.p_Pa);
    }
    CHECK(mismatched == 0);
    CHECK(converged > n / 2);
    CHECK(to_scalar > 0);  // the starts past the table's top leave it: the hand-back path ran
}
