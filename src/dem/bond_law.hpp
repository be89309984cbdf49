#pragma once
// Central-force pair laws ("bond laws") derived from each phase's Murnaghan EOS (spec §1, §5).
//
// Every law is written in one scale-free form. For a pair with rest length l0 = r_i + r_j, length l and
// stretch s = l / l0, the central force (positive = repulsive) is
//     F = h * l0 * phi(s),          phi in Pa,  phi(1) = 0,  phi > 0 for s < 1,
// and the pair energy is U = h * l0^2 * Phi(s) with Phi(s) = integral_s^1 phi(s') ds' (Phi(1) = 0).
// h is the element thickness (plane strain, cylinders of height h). Because phi depends only on s, a radius
// change (Eq. 12) acts through l0 alone and the same law serves every element size.
//
// Mixing rule (spec §1 req. 2): a pair with product fractions lambda_i, lambda_j uses
//     phi(s) = (1 - lam) phi_parent(s) + lam phi_product(s),   lam = (lambda_i + lambda_j) / 2,
// each phase's phi calibrated on its own lattice (its own V0). With lambda = 0 only the parent is evaluated.
//
// Laws (HOOMD-style evaluators: small value classes, no virtual calls; the neighbour loop is templated on them):
//  - HydrostaticMurnaghanBond (Option A): phi(s) = (s / sqrt3) B0 [s^(-2 beta) - 1]. A perfect triangular
//    lattice in isotropic compression has p = B0[(V0/V)^beta - 1] exactly (V/V0 = s^2). Small-strain P-wave
//    modulus 1.5 K, so c_L = sqrt(1.5 K / rho0).
//  - UniaxialTabulatedBond (Option A', default): phi tabulated so that the lattice in uniaxial strain along x
//    in the calibration orientation has sigma_xx(V/V0) = p_Murnaghan(V/V0). Small-strain c_L = sqrt(K/rho0).
//    Calibration angle 30 deg (bonds at 30, 90, 150 deg to x: close-packed rows along y, the study's flyer
//    plate): closed form phi(s) = p(a) s / (sqrt3 a), s = sqrt(3/4 a^2 + 1/4). Calibration angle 0 deg (a bond
//    along x): recursion marching outward from s = 1 (the +-60 deg bonds are always nearer s = 1).
//    The table is a GSL natural cubic spline on a uniform grid in s (values and second derivatives per node,
//    evaluated without GSL's search; energy = the spline's exact integral); outside [s_min, s_max] phi is
//    continued linearly with the end slope. The force loop uses psi(q) = phi(s)/s on a uniform grid in q = s^2
//    (ForceTable), which avoids the square root and the division by l per pair.
#include "thermo/murnaghan.hpp"

#include <cmath>
#include <cstddef>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace shockdem::dem {

enum class BondLawKind { HydrostaticMurnaghan /* Option A */, UniaxialTabulated /* Option A', default */ };

// "murnaghan_hydrostatic" | "uniaxial_tabulated"; throws InputError naming `where` for anything else.
BondLawKind parse_bond_law_kind(const std::string& name, const std::string& where);
const char* bond_law_kind_name(BondLawKind k);

struct BondLawParams {
    BondLawKind kind = BondLawKind::UniaxialTabulated;
    double calibration_angle_deg = 30.0;  // Option A' only: 30 (study flyer orientation) or 0 (bond along x), mod 60
    double s_min = 0.55;                  // table range in s = l/l0 (spec: down to l ~ 0.55 d0)
    double s_max = 1.5;
    std::size_t table_intervals = 4096;
};

// The EOS data a bond law is built from (thermo::Phase::eos() of each phase; the mechanics knows nothing else).
struct BondLawMaterial {
    thermo::MurnaghanEos parent;
    std::optional<thermo::MurnaghanEos> product;  // absent: lambda must stay 0
};

// Result of one evaluation at stretch s.
struct BondValue {
    double phi = 0.0;     // [Pa]
    double dphi_ds = 0.0; // [Pa]
};

// A uniform-grid cubic spline (values and second derivatives at the nodes, as GSL's natural spline gives them).
class CubicTable {
public:
    CubicTable() = default;
    // Fits a GSL natural cubic spline through (s_k, phi_k) on a uniform grid and stores it. Also tabulates the
    // running integral so energy() is exact for the spline.
    CubicTable(double s_min, double s_max, const std::vector<double>& phi);
    BondValue eval(double s) const {
        const double t = (s - s_min_) * inv_ds_;
        if (!(t >= 0.0 && t < n_)) return extrapolate(s);
        const std::size_t k = static_cast<std::size_t>(t);
        const double b = t - static_cast<double>(k), a = 1.0 - b;
        const double* q = &ym_[2 * k];  // y_k, m_k, y_k+1, m_k+1: one cache line in the hot loop
        const double y0 = q[0], m0 = q[1], y1 = q[2], m1 = q[3];
        BondValue v;
        v.phi = a * y0 + b * y1 + h2_6_ * ((a * a * a - a) * m0 + (b * b * b - b) * m1);
        v.dphi_ds = (y1 - y0) * inv_ds_ + ds_6_ * ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1);
        return v;
    }
    // integral_s^1 phi(s') ds'
    double energy(double s) const;
    double s_min() const { return s_min_; }
    double s_max() const { return s_max_; }
    double second_derivative_at_node(std::size_t k) const { return m_[k]; }

private:
    BondValue extrapolate(double s) const;
    double primitive(double s) const;  // integral_{s_min}^s phi
    double s_min_ = 0, s_max_ = 0, ds_ = 0, inv_ds_ = 0;
    double n_ = 0;  // number of intervals as a double
    double h2_6_ = 0, ds_6_ = 0;  // ds^2 / 6, ds / 6
    std::vector<double> y_, m_, cumulative_;
    std::vector<double> ym_;  // y and m interleaved per node
    double primitive_at_one_ = 0;
};

// The hot-path form of a law: psi(q) = phi(s) / s as a function of q = s^2, so that the force over length is
// F / l = h psi(l^2 / l0^2) with no square root or per-pair division by l (spec-free optimisation; same physics).
// A GSL natural cubic spline on a uniform grid in q, stored as per-interval polynomial coefficients in the
// local coordinate (Horner form); continued linearly outside the grid. Agrees with phi(s)/s to ~1e-10.
class ForceTable {
public:
    ForceTable() = default;
    template <class Phi>
    ForceTable(double q_min, double q_max, std::size_t intervals, Phi&& phi_of_s);
    double psi(double q) const {
        const double t = (q - q_min_) * inv_dq_;
        if (!(t >= 0.0 && t < n_)) return extrapolate(q);
        const std::size_t k = static_cast<std::size_t>(t);
        const double b = t - static_cast<double>(k);
        const double* c = &c_[4 * k];
        return c[0] + b * (c[1] + b * (c[2] + b * c[3]));
    }

private:
    void build(double q_min, double q_max, const std::vector<double>& psi);
    double extrapolate(double q) const;
    double q_min_ = 0, q_max_ = 0, inv_dq_ = 0, n_ = 0;
    double lo_value_ = 0, lo_slope_ = 0, hi_value_ = 0, hi_slope_ = 0;  // per unit q
    std::vector<double> c_;
};

template <class Phi>
ForceTable::ForceTable(double q_min, double q_max, std::size_t intervals, Phi&& phi_of_s) {
    std::vector<double> psi(intervals + 1);
    for (std::size_t k = 0; k <= intervals; ++k) {
        const double q = q_min + (q_max - q_min) * static_cast<double>(k) / static_cast<double>(intervals);
        const double s = std::sqrt(q);
        psi[k] = std::abs(q - 1.0) < 1e-12 ? 0.0 : phi_of_s(s) / s;  // the rest length is force free exactly
    }
    build(q_min, q_max, psi);
}

class HydrostaticMurnaghanBond {
public:
    explicit HydrostaticMurnaghanBond(const BondLawMaterial& m);
    BondValue eval(double s, double lam) const {
        BondValue v = eval_phase(parent_, s);
        if (lam != 0.0) {
            const BondValue w = eval_phase(product_, s);
            v.phi += lam * (w.phi - v.phi);
            v.dphi_ds += lam * (w.dphi_ds - v.dphi_ds);
        }
        return v;
    }
    // psi(q) = phi(s)/s at q = s^2 (the force loop's form): (B0/sqrt3)[q^-beta - 1], closed form.
    double psi(double q, double lam) const {
        double v = parent_.B0_over_sqrt3 * (std::pow(q, -0.5 * parent_.two_beta) - 1.0);
        if (lam != 0.0) v += lam * (product_.B0_over_sqrt3 * (std::pow(q, -0.5 * product_.two_beta) - 1.0) - v);
        return v;
    }
    double energy(double s, double lam) const;
    // |dphi/ds| at s = 1 of the parent [Pa]: the rest bond stiffness is k0 = h * rest_stiffness().
    double rest_stiffness() const;
    BondLawKind kind() const { return BondLawKind::HydrostaticMurnaghan; }

private:
    struct Coeff { double B0_over_sqrt3, two_beta; };
    static BondValue eval_phase(const Coeff& c, double s);
    static double energy_phase(const Coeff& c, double s);
    Coeff parent_{}, product_{};
};

class UniaxialTabulatedBond {
public:
    UniaxialTabulatedBond(const BondLawMaterial& m, const BondLawParams& p);
    BondValue eval(double s, double lam) const {
        BondValue v = parent_.eval(s);
        if (lam != 0.0) {
            const BondValue w = product_.eval(s);
            v.phi += lam * (w.phi - v.phi);
            v.dphi_ds += lam * (w.dphi_ds - v.dphi_ds);
        }
        return v;
    }
    double psi(double q, double lam) const {
        double v = parent_force_.psi(q);
        if (lam != 0.0) v += lam * (product_force_.psi(q) - v);
        return v;
    }
    double energy(double s, double lam) const;
    double rest_stiffness() const;
    double calibration_angle_deg() const { return angle_deg_; }
    BondLawKind kind() const { return BondLawKind::UniaxialTabulated; }
    const CubicTable& parent_table() const { return parent_; }

    // The calibration target, exposed for tests: phi on the calibration path of one phase, in closed form
    // (30 deg) or by the recursion (0 deg), before spline fitting.
    static std::vector<double> calibrate(const thermo::MurnaghanEos& eos, double angle_deg, double s_min, double s_max,
                                         std::size_t intervals);

private:
    CubicTable parent_, product_;
    ForceTable parent_force_, product_force_;
    double angle_deg_ = 30.0;
};

using BondLaw = std::variant<HydrostaticMurnaghanBond, UniaxialTabulatedBond>;

// Builds the law; throws InputError for non-physical parameters (s range, angle not 0 or 30 mod 60).
BondLaw make_bond_law(const BondLawParams& p, const BondLawMaterial& m);

// phi, energy and rest stiffness through the variant (not for inner loops).
BondValue bond_value(const BondLaw& law, double s, double lam);
double bond_energy(const BondLaw& law, double s, double lam);
double bond_rest_stiffness(const BondLaw& law);

// Small-strain longitudinal wave speed of a perfect triangular lattice with this law:
// c_L = sqrt(9 k0 d^2 / (8 m)) with k0 = h * rest_stiffness and m = rho0 (sqrt3/2) d^2 h, i.e.
// c_L = sqrt(3 sqrt3 rest_stiffness / (4 rho0)), independent of d and h and of the orientation (a triangular
// lattice is elastically isotropic at small strain).
double lattice_wave_speed(const BondLaw& law, double rho0_kg_m3);

// TEMP STUB (replaced by the bond-law branch)
inline double rest_radius_ratio(const BondLawMaterial& m, double lambda) {
    if (!m.product || lambda == 0.0) return 1.0;
    return std::sqrt(1.0 - lambda + lambda * m.product->V0_m3_kg / m.parent.V0_m3_kg);
}

} // namespace shockdem::dem
