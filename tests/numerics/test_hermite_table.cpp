// HermiteTable (numerics/hermite_table.hpp): the interpolant against the functions it tabulates, within the cubic
// Hermite bound h^4 max|f''''| / 384; value(x, m) gives operator()(x)[m]'s bits; the range is half open.
#include "numerics/hermite_table.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace shockdem;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

} // namespace

TEST_CASE("a Hermite table interpolates within the cubic Hermite error bound", "[numerics][hermite]") {
    // exp(x) and sin(3 x) on [-1, 2), 64 intervals: h = 3/64, max|f''''| = e^2 (exp) and 81 (sin 3x).
    const numerics::HermiteTable<2> table(-1.0, 2.0, 64, [](double x, std::array<double, 2>& v, std::array<double, 2>& d) {
        v = {std::exp(x), std::sin(3.0 * x)};
        d = {std::exp(x), 3.0 * std::cos(3.0 * x)};
    });
    const double h = 3.0 / 64.0, h4 = h * h * h * h;
    // h^4 max|f''''| / 384 (the classical bound), doubled for the round-off of the Horner form
    const double bound_exp = 2.0 * h4 * std::exp(2.0) / 384.0, bound_sin = 2.0 * h4 * 81.0 / 384.0;
    double err_exp = 0.0, err_sin = 0.0;
    for (int k = 0; k < 3000; ++k) {
        const double x = -1.0 + 3.0 * (k + 0.37) / 3000.0;
        const auto v = table(x);
        err_exp = std::max(err_exp, std::abs(v[0] - std::exp(x)));
        err_sin = std::max(err_sin, std::abs(v[1] - std::sin(3.0 * x)));
        CHECK(same_bits(table.value(x, 0), v[0]));
        CHECK(same_bits(table.value(x, 1), v[1]));
    }
    CHECK(err_exp < bound_exp);
    CHECK(err_sin < bound_sin);
    CHECK(err_sin > 0.01 * bound_sin);  // not vacuous: the table is coarse enough to show its error
    // a hair below the top: the last interval, the node value at the top to its error
    CHECK(std::abs(table.value(std::nextafter(2.0, 0.0), 0) - std::exp(2.0)) < bound_exp);
    CHECK(table.contains(-1.0));
    CHECK(!table.contains(2.0));
}
