#pragma once
// M smooth functions of one variable on a uniform grid, as piecewise cubic Hermite interpolants of their values
// and exact derivatives at the nodes. Per interval the M cubics are stored as Horner coefficients in the local
// coordinate t in [0, 1), so one evaluation is one index computation and M four-term polynomials from one or two
// cache lines. Interpolation error <= h^4 max|f''''| / 384 per function (h the spacing): the caller picks h for
// the accuracy it states. Outside [x_min, x_max) contains() is false and the caller evaluates the function itself.
#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <vector>

namespace shockdem::numerics {

template <std::size_t M>
class HermiteTable {
public:
    HermiteTable() = default;
    // f(x, values, derivatives) fills the M values and derivatives at x; intervals >= 1.
    template <class F>
    HermiteTable(double x_min, double x_max, std::size_t intervals, F&& f)
        : x_min_(x_min), x_max_(x_max), n_(static_cast<double>(intervals)) {
        if (!(x_max > x_min) || intervals < 1) throw std::invalid_argument("HermiteTable: empty range");
        const double h = (x_max - x_min) / n_;
        inv_h_ = 1.0 / h;
        coef_.resize(intervals * 4 * M);
        std::array<double, M> v0{}, d0{}, v1{}, d1{};
        f(x_min, v0, d0);
        for (std::size_t k = 0; k < intervals; ++k) {
            const double x1 = k + 1 == intervals ? x_max : x_min + h * static_cast<double>(k + 1);
            f(x1, v1, d1);
            double* c = &coef_[k * 4 * M];
            for (std::size_t m = 0; m < M; ++m) {
                c[4 * m + 0] = v0[m];
                c[4 * m + 1] = h * d0[m];
                c[4 * m + 2] = 3.0 * (v1[m] - v0[m]) - h * (2.0 * d0[m] + d1[m]);
                c[4 * m + 3] = 2.0 * (v0[m] - v1[m]) + h * (d0[m] + d1[m]);
            }
            v0 = v1;
            d0 = d1;
        }
    }

    bool contains(double x) const { return x >= x_min_ && x < x_max_; }
    // What a vector kernel needs to do the lookup itself (thermo/mixture_batch.hpp): 4 M coefficients per interval.
    struct View {
        const double* coef;
        double x_min, x_max, inv_h, n;
    };
    View view() const { return {coef_.data(), x_min_, x_max_, inv_h_, n_}; }
    double x_min() const { return x_min_; }
    double x_max() const { return x_max_; }

    // The M interpolated values at x; x must be inside (contains(x)).
    std::array<double, M> operator()(double x) const {
        double t;
        const double* c = interval(x, t);
        std::array<double, M> out;
        for (std::size_t m = 0; m < M; ++m) out[m] = horner(c + 4 * m, t);
        return out;
    }
    // Function m alone at x (the same bits as operator()(x)[m], a quarter of the loads for M = 2).
    double value(double x, std::size_t m) const {
        double t;
        const double* c = interval(x, t);  // sets t: not in the same call's arguments (unsequenced)
        return horner(c + 4 * m, t);
    }

private:
    // The coefficients of x's interval and the local coordinate t in [0, 1).
    const double* interval(double x, double& t) const {
        const double u = (x - x_min_) * inv_h_;
        double kf = std::floor(u);
        if (kf >= n_) kf = n_ - 1.0;  // x a hair below x_max: last interval
        t = u - kf;
        return &coef_[static_cast<std::size_t>(kf) * 4 * M];
    }
    static double horner(const double* c, double t) { return c[0] + t * (c[1] + t * (c[2] + t * c[3])); }
    double x_min_ = 0.0, x_max_ = 0.0, n_ = 0.0, inv_h_ = 0.0;
    std::vector<double> coef_;
};

} // namespace shockdem::numerics
