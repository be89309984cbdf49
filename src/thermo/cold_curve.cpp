#include "thermo/cold_curve.hpp"

#include "core/error.hpp"
#include "numerics/brent_root.hpp"

#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <stdexcept>

namespace shockdem::thermo {

std::string_view cold_curve_form_name(ColdCurveForm f) {
    switch (f) {
    case ColdCurveForm::Murnaghan: return "murnaghan";
    case ColdCurveForm::Vinet: return "vinet";
    case ColdCurveForm::BirchMurnaghan3: return "birch-murnaghan-3";
    }
    return "?";
}

MurnaghanEos ColdCurve::to_murnaghan() const {
    if (form != ColdCurveForm::Murnaghan)
        throw std::logic_error(fmt::format("ColdCurve::to_murnaghan: a '{}' curve has no Murnaghan EOS",
                                           cold_curve_form_name(form)));
    return {V0_m3_kg, K0_Pa / K0_prime, K0_prime};
}

namespace {
double eta_of(const ColdCurve& c) { return 1.5 * (c.K0_prime - 1.0); }
double c_of(const ColdCurve& c) { return 0.75 * (c.K0_prime - 4.0); }
} // namespace

double ColdCurve::pressure(double V) const {
    switch (form) {
    case ColdCurveForm::Murnaghan: {
        // MurnaghanEos::pressure's arithmetic exactly.
        const double B0 = K0_Pa / K0_prime;
        return B0 * (std::pow(V0_m3_kg / V, K0_prime) - 1.0);
    }
    case ColdCurveForm::Vinet: {
        const double f = std::cbrt(V / V0_m3_kg);
        return 3.0 * K0_Pa * (1.0 - f) / (f * f) * std::exp(eta_of(*this) * (1.0 - f));
    }
    case ColdCurveForm::BirchMurnaghan3: {
        const double f = std::cbrt(V / V0_m3_kg), y = 1.0 / (f * f);
        return 1.5 * K0_Pa * (std::pow(f, -7.0) - std::pow(f, -5.0)) * (1.0 + c_of(*this) * (y - 1.0));
    }
    }
    return 0.0;
}

double ColdCurve::pressure_at_ratio(double a) const {
    if (form == ColdCurveForm::Murnaghan) {
        const double B0 = K0_Pa / K0_prime;
        return B0 * (std::pow(a, -K0_prime) - 1.0);
    }
    return pressure(a * V0_m3_kg);
}

double ColdCurve::energy(double V) const {
    const double a = V / V0_m3_kg;
    switch (form) {
    case ColdCurveForm::Murnaghan: {
        // mg_cold_energy's former arithmetic exactly.
        const double b = K0_prime, B0 = K0_Pa / K0_prime;
        return B0 * V0_m3_kg * ((std::pow(a, 1.0 - b) - 1.0) / (b - 1.0) - (1.0 - a));
    }
    case ColdCurveForm::Vinet: {
        const double eta = eta_of(*this), x = 1.0 - std::cbrt(a);
        return 9.0 * K0_Pa * V0_m3_kg / (eta * eta) * (1.0 + (eta * x - 1.0) * std::exp(eta * x));
    }
    case ColdCurveForm::BirchMurnaghan3: {
        const double f = std::cbrt(a), y1 = 1.0 / (f * f) - 1.0;
        return 9.0 * K0_Pa * V0_m3_kg / 16.0 * (K0_prime * y1 * y1 * y1 + y1 * y1 * (2.0 - 4.0 * y1));
    }
    }
    return 0.0;
}

void ColdCurve::pressure_and_modulus(double V, double& p, double& K) const {
    if (form != ColdCurveForm::Vinet) {
        p = pressure(V);
        K = bulk_modulus_at_volume(V);
        return;
    }
    const double eta = eta_of(*this), f = std::cbrt(V / V0_m3_kg), e = std::exp(eta * (1.0 - f));
    p = 3.0 * K0_Pa * (1.0 - f) / (f * f) * e;
    K = K0_Pa / (f * f) * e * (2.0 + (eta - 1.0) * f - eta * f * f);
}

double ColdCurve::bulk_modulus_at_volume(double V) const {
    const double a = V / V0_m3_kg;
    switch (form) {
    case ColdCurveForm::Murnaghan: return K0_Pa * std::pow(a, -K0_prime);
    case ColdCurveForm::Vinet: {
        const double eta = eta_of(*this), f = std::cbrt(a);
        return K0_Pa / (f * f) * std::exp(eta * (1.0 - f)) * (2.0 + (eta - 1.0) * f - eta * f * f);
    }
    case ColdCurveForm::BirchMurnaghan3: {
        const double f = std::cbrt(a), y = 1.0 / (f * f), c = c_of(*this);
        const double y25 = std::pow(y, 2.5), y35 = y25 * y, y45 = y35 * y;
        return K0_Pa * ((3.5 * y35 - 2.5 * y25) * (1.0 + c * (y - 1.0)) + c * (y45 - y35));
    }
    }
    return 0.0;
}

double ColdCurve::spinodal_ratio() const {
    switch (form) {
    case ColdCurveForm::Murnaghan: return std::numeric_limits<double>::infinity();
    case ColdCurveForm::Vinet: {
        // K = 0 where eta f^2 + (1 - eta) f - 2 = 0 (the positive root; K0' > 1 so eta > 0).
        const double eta = eta_of(*this);
        const double f = ((eta - 1.0) + std::sqrt((eta - 1.0) * (eta - 1.0) + 8.0 * eta)) / (2.0 * eta);
        return f * f * f;
    }
    case ColdCurveForm::BirchMurnaghan3: {
        // K(y) > 0 at y = 1; march y = f^-2 down in steps of 0.005 to the first K <= 0, then Brent. No sign change
        // before y = 0.005 (a = 2800): the curve has no spinodal in reach; that a is returned.
        auto K_of_y = [&](double y) { return bulk_modulus_at_volume(V0_m3_kg * std::pow(y, -1.5)); };
        double hi = 1.0;
        for (double y = 0.995; y > 0.004; y -= 0.005) {
            if (K_of_y(y) <= 0.0) {
                const auto r = numerics::brent_root(K_of_y, y, hi, {0.0, 1e-14});
                if (!r) break;
                return std::pow(*r, -1.5);
            }
            hi = y;
        }
        return std::pow(0.005, -1.5);
    }
    }
    return 0.0;
}

double ColdCurve::min_pressure() const {
    if (form == ColdCurveForm::Murnaghan) return -K0_Pa / K0_prime;
    return pressure_at_ratio(spinodal_ratio());
}

double ColdCurve::volume(double p) const {
    if (form == ColdCurveForm::Murnaghan) {
        // MurnaghanEos::volume's arithmetic exactly.
        const double B0 = K0_Pa / K0_prime;
        return V0_m3_kg * std::pow(p / B0 + 1.0, -1.0 / K0_prime);
    }
    const std::string_view name = cold_curve_form_name(form);
    auto f = [&](double a) { return pressure_at_ratio(a) - p; };
    double lo = 1.0, hi = 1.0;
    if (p < 0.0) {
        hi = spinodal_ratio();
        if (f(hi) > 0.0)
            throw SolverError(fmt::format("{} cold curve: p = {:.6g} GPa is below its least pressure {:.6g} GPa "
                                          "(the spinodal at V/V0 = {:.6g})",
                                          name, p * 1e-9, pressure_at_ratio(hi) * 1e-9, hi));
    } else if (p > 0.0) {
        // Compress in steps of 10 % while K stays positive, until p is passed.
        lo = 0.9;
        while (f(lo) < 0.0) {
            if (!(bulk_modulus_at_volume(lo * V0_m3_kg) > 0.0) || lo < 0.05)
                throw SolverError(fmt::format("{} cold curve: p = {:.6g} GPa is not reached on its stable branch "
                                              "(V/V0 down to {:.3g})",
                                              name, p * 1e-9, lo));
            lo *= 0.9;
        }
    } else {
        return V0_m3_kg;
    }
    const auto a = numerics::brent_root(f, lo, hi, {0.0, 1e-15});
    if (!a) throw SolverError(fmt::format("{} cold curve: no volume for p = {:.6g} GPa", name, p * 1e-9));
    return *a * V0_m3_kg;
}

} // namespace shockdem::thermo
