#pragma once
// Central-force pair laws ("bond laws") derived from each phase's cold curve (spec §1, §5): Option A' (the default)
// and the lambda stack from any form of thermo::ColdCurve (Murnaghan, Vinet, BM3); Option A's closed form from
// Murnaghan only.
//
// Every law is written in one scale-free form. For a pair with rest length l0 = r_i + r_j, length l and
// stretch s = l / l0, the central force (positive = repulsive) is
//     F = h * l0 * phi(s),          phi in Pa,  phi(1) = 0,  phi > 0 for s < 1,
// and the pair energy is U = h * l0^2 * Phi(s) with Phi(s) = integral_s^1 phi(s') ds' (Phi(1) = 0).
// h is the element thickness (plane strain, cylinders of height h). Because phi depends only on s, a radius
// change (Eq. 12) acts through l0 alone and the same law serves every element size.
//
// Mixing rule (spec §1 req. 2): a pair with product fractions lambda_i, lambda_j uses lam = (lambda_i + lambda_j)/2
// and the law of a lattice made entirely of mixture lam, calibrated so that mechanics and thermodynamics agree:
// the lam lattice, strained from its OWN rest state (spacing 2 r(lam), rest_radius_ratio below) to the area
// ratio a = V / V0mix(lam), has the mixture pressure of thermo/mixture.hpp,
//     p_lam(a) = p_mix(a V0mix(lam), lam),   (1 - lam) V_parent(p) + lam V_product(p) = V   (lam a MASS fraction),
// in the law's calibration state (Option A': uniaxial strain in the calibration orientation; Option A:
// isotropic compression). The earlier rule phi = (1 - lam) phi_parent + lam phi_product (each phase on its own
// lattice) is a Voigt-like average of stiffnesses while p_mix is a Reuss-like (common-pressure) one: they
// differ by ~1 % at lam = 0.5, V/V0 = 0.8, so the element pressure from J (thermodynamics) and the bond
// stress (mechanics) disagreed.
// Implementation: a "lambda stack" of tables at nodes lam_k = k / N (N = lambda_intervals), each calibrated
// from p_lam_k; node 0 and node N are the pure phases' full-resolution tables (unchanged: lam == 0 evaluates
// the parent only, the hot path), the interior nodes are coarser (mixture_table_intervals). Between nodes,
// force and energy are both interpolated linearly in lam, so for fixed lam the energy is still the integral of
// the force, and psi(1, lam) = 0 exactly (q = 1 is a node of every table, and both neighbours vanish there).
//
// Laws (HOOMD-style evaluators: small value classes, no virtual calls; the neighbour loop is templated on them):
//  - HydrostaticMurnaghanBond (Option A): phi(s) = (s / sqrt3) B0 [s^(-2 beta) - 1]. A perfect triangular
//    lattice in isotropic compression has p = B0[(V0/V)^beta - 1] exactly (V/V0 = s^2). Small-strain P-wave
//    modulus 1.5 K, so c_L = sqrt(1.5 K / rho0). Murnaghan phases only (make_bond_law refuses a Vinet / BM3 one).
//  - UniaxialTabulatedBond (Option A', default): phi tabulated so that the lattice in uniaxial strain along x
//    in the calibration orientation has sigma_xx(V/V0) = p_c(V/V0), the phase's cold curve (ColdCurve::
//    pressure_at_ratio, any form). Small-strain c_L = sqrt(K0/rho0).
//    Calibration angle 30 deg (bonds at 30, 90, 150 deg to x: close-packed rows along y, the study's flyer
//    plate): closed form phi(s) = p(a) s / (sqrt3 a), s = sqrt(3/4 a^2 + 1/4). Calibration angle 0 deg (a bond
//    along x): recursion marching outward from s = 1 (the +-60 deg bonds are always nearer s = 1).
//    The table is a GSL natural cubic spline on a uniform grid in s (values and second derivatives per node,
//    evaluated without GSL's search; energy = the spline's exact integral); outside [s_min, s_max] phi is
//    continued linearly with the end slope. The force loop uses psi(q) = phi(s)/s on a uniform grid in q = s^2
//    (ForceTable), which avoids the square root and the division by l per pair.
#include "thermo/cold_curve.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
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
    // The lambda stack (materials with a product phase only). Measured with the study's iron (test_dem
    // "[.measure]" in tests/dem/test_bond_law.cpp), as max |stress - p_mix| / max(|p_mix|, 1 GPa) over
    // V/V0alpha = 0.7-1 at the worst lambdas (midway between nodes): linear interpolation in lambda errs by
    // ~ (1/8) N^-2 |d2p/dlam2|: 2.4e-5 at N = 16, 5.9e-6 at N = 32, 1.5e-6 at N = 64 (Options A and A' 30 deg).
    // N = 32 is 17x inside the 1e-4 target with 31 interior tables. Node tables alone (at lambda = k/N): on
    // 1024 intervals 3e-10 (A' 30 deg) / 8e-11 (A), but 1.0e-5 for A' 0 deg, whose recursion's cubic
    // interpolation of phi(s60) dominates (1.2e-4 on 512 intervals, 4.9e-4 on 256): the 0 deg calibration is
    // what sets 1024 (its total off-node error is then 3.1e-5).
    std::size_t lambda_intervals = 32;
    std::size_t mixture_table_intervals = 1024;
};

// The cold curves a bond law is built from (thermo::Phase::cold() of each phase; the mechanics knows nothing else).
struct BondLawMaterial {
    thermo::ColdCurve parent;
    std::optional<thermo::ColdCurve> product;  // absent: lambda must stay 0
};

// Zero-pressure specific volume of the mixture with product MASS fraction lambda [m^3/kg]:
// V0mix = (1 - lambda) V0parent + lambda V0product (thermo/mixture.hpp at p = 0). Without a product: V0parent.
inline double mixture_rest_volume(const BondLawMaterial& m, double lambda) {
    return m.product ? (1.0 - lambda) * m.parent.V0_m3_kg + lambda * m.product->V0_m3_kg : m.parent.V0_m3_kg;
}

// Rest radius of an element with product mass fraction lambda over its parent-phase radius r0, the radius rule
// the coupling applies (spec §1, Eq. 12's role). In 2D an element's rest area is proportional to r^2 and, at
// fixed mass, to its zero-pressure specific volume, so
//     r / r0 = sqrt(V0mix(lambda) / V0parent) = sqrt(1 - lambda + lambda V0product / V0parent).
// With it a lattice of mixture lambda at rest (all bonds at l0 = r_i + r_j) has the mixture EOS's zero pressure.
// Why not the study's Eq. 12, r = r0 (1 - lambda + lambda V0parent / V0product)^(-1/2): Eq. 12 is exact when
// lambda is a VOLUME fraction (area A/A0 = rho_parent / ((1 - phi) rho_parent + phi rho_product)), but the
// model's lambda is a MASS fraction (thermo/mixture.hpp, kinetics); the two agree at lambda = 0 and 1 and differ
// by at most 0.032 % in radius (at lambda = 0.5 for iron), which is enough to leave an Eq.-12 rest lattice at
// +0.098 GPa of mixture pressure (verification dem.mixture_pressure reports it).
inline double rest_radius_ratio(const BondLawMaterial& m, double lambda) {
    return std::sqrt(mixture_rest_volume(m, lambda) / m.parent.V0_m3_kg);
}
// The study's Eq. 12 form, for the comparison row only (see rest_radius_ratio).
inline double study_eq12_radius_ratio(const BondLawMaterial& m, double lambda) {
    if (!m.product) return 1.0;
    return 1.0 / std::sqrt(1.0 - lambda + lambda * m.parent.V0_m3_kg / m.product->V0_m3_kg);
}

// The calibration pressure of the lam lattice as a function of its own area ratio a = V / V0mix(lam):
// p_lam(a) = p_mix(a V0mix(lam), lam) (thermo::mixture_pressure, Newton). At lam = 0 the parent's cold
// curve, at lam = 1 the product's. Throws SolverError if the mixture solve fails.
double mixture_pressure_of_ratio(const BondLawMaterial& m, double lambda, double a);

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
    std::size_t bytes() const { return sizeof(double) * (y_.size() + m_.size() + cumulative_.size() + ym_.size()); }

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
// Layout for the lookup: n + 2 intervals of 4 coefficients, the first and the last being the linear
// continuations below q_min and above q_max (c2 = c3 = 0), so psi() is one clamped index, one 32-byte load and
// Horner with no branch: the pair pass compiles to straight-line code the vectoriser can take, and an
// extrapolated q costs the same as a tabulated one. NaN maps to the low interval and stays NaN.
class ForceTable {
public:
    ForceTable() = default;
    template <class Phi>
    ForceTable(double q_min, double q_max, std::size_t intervals, Phi&& phi_of_s);
    double psi(double q) const {
        const double t = (q - q_min_) * inv_dq_;
        // Interval k of the grid is coefficient row k + 1; t < 0 takes row 0, t >= n row n + 1. std::max(-1, t)
        // turns NaN into -1 (a valid row), so no input reads outside the table.
        const double tc = std::min(n_, std::max(-1.0, t));
        const long k = tc < 0.0 ? -1L : static_cast<long>(tc);
        const double b = t - static_cast<double>(k);
        const double* c = &c_[4 * static_cast<std::size_t>(k + 1)];
        return c[0] + b * (c[1] + b * (c[2] + b * c[3]));
    }
    std::size_t bytes() const { return sizeof(double) * c_.size(); }
    struct View {  // what a vector kernel needs to do psi()'s lookup itself (simd_kernels.hpp)
        const double* c;  // n + 2 rows of 4 coefficients
        double q_min, inv_dq, n;
    };
    View view() const { return {c_.data(), q_min_, inv_dq_, n_}; }

private:
    void build(double q_min, double q_max, const std::vector<double>& psi);
    double q_min_ = 0, q_max_ = 0, inv_dq_ = 0, n_ = 0;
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

// One interior node of the lambda stack: the law of the lattice of mixture lam_k, in both forms (s-spline for
// eval/energy, q-table for the force loop).
struct MixtureNode {
    CubicTable phi;
    ForceTable force;
};

// Where lam (0 < lam < 1) falls in the stack: lower node k in [0, N-1] and the weight w in [0, 1) of node k+1.
struct LambdaBracket {
    std::size_t k = 0;
    double w = 0.0;
};
inline LambdaBracket bracket_lambda(double lam, std::size_t n) {
    const double t = lam * static_cast<double>(n);
    std::size_t k = t > 0.0 ? static_cast<std::size_t>(t) : 0;
    if (k >= n) k = n - 1;
    return {k, t - static_cast<double>(k)};
}
inline double lerp_lambda(double lo, double hi, double w) { return lo + w * (hi - lo); }
inline BondValue lerp_lambda(const BondValue& lo, const BondValue& hi, double w) {
    return {lerp_lambda(lo.phi, hi.phi, w), lerp_lambda(lo.dphi_ds, hi.dphi_ds, w)};
}
// The stack's rule for every quantity of a law (force, psi, energy): linear in lambda between the two nodes around
// lam (0 < lam < 1 of a stack with n intervals); node(k) evaluates node k (0 the parent, n the product).
template <class Node>
inline auto interpolate_lambda(double lam, std::size_t n, Node&& node) {
    const LambdaBracket b = bracket_lambda(lam, n);
    const auto lo = node(b.k);
    return b.w == 0.0 ? lo : lerp_lambda(lo, node(b.k + 1), b.w);
}

class HydrostaticMurnaghanBond {
public:
    explicit HydrostaticMurnaghanBond(const BondLawMaterial& m, const BondLawParams& p = {});
    BondValue eval(double s, double lam) const {
        if (lam == 0.0 || !has_product_) return eval_phase(parent_, s);
        if (!(lam < 1.0)) return eval_phase(product_, s);
        return interpolate_lambda(lam, n_lam_, [&](std::size_t k) { return eval_node(k, s); });
    }
    // psi(q) = phi(s)/s at q = s^2 (the force loop's form): pure phases (B0/sqrt3)[q^-beta - 1], closed form;
    // a mixture p_lam(q)/sqrt3 from the stack.
    double psi(double q, double lam) const {
        if (lam == 0.0 || !has_product_) return psi_phase(parent_, q);
        return mixed_psi(q, lam);
    }
    double energy(double s, double lam) const;
    // |dphi/ds| at s = 1 of the parent [Pa]: the rest bond stiffness is k0 = h * rest_stiffness().
    double rest_stiffness() const;
    BondLawKind kind() const { return BondLawKind::HydrostaticMurnaghan; }
    std::size_t lambda_intervals() const { return n_lam_; }
    std::size_t mixture_stack_bytes() const;

private:
    struct Coeff { double B0_over_sqrt3, two_beta; };
    static BondValue eval_phase(const Coeff& c, double s);
    static double energy_phase(const Coeff& c, double s);
    static double psi_phase(const Coeff& c, double q) { return c.B0_over_sqrt3 * (std::pow(q, -0.5 * c.two_beta) - 1.0); }
    BondValue eval_node(std::size_t k, double s) const {
        return k == 0 ? eval_phase(parent_, s) : k == n_lam_ ? eval_phase(product_, s) : stack_[k - 1].phi.eval(s);
    }
    double psi_node(std::size_t k, double q) const {
        return k == 0 ? psi_phase(parent_, q) : k == n_lam_ ? psi_phase(product_, q) : stack_[k - 1].force.psi(q);
    }
    double energy_node(std::size_t k, double s) const {
        return k == 0 ? energy_phase(parent_, s) : k == n_lam_ ? energy_phase(product_, s) : stack_[k - 1].phi.energy(s);
    }
    double mixed_psi(double q, double lam) const {
        if (!(lam < 1.0)) return psi_phase(product_, q);
        return interpolate_lambda(lam, n_lam_, [&](std::size_t k) { return psi_node(k, q); });
    }
    Coeff parent_{}, product_{};
    bool has_product_ = false;
    std::size_t n_lam_ = 1;
    std::vector<MixtureNode> stack_;  // nodes 1 .. N-1
};

class UniaxialTabulatedBond {
public:
    UniaxialTabulatedBond(const BondLawMaterial& m, const BondLawParams& p);
    BondValue eval(double s, double lam) const {
        if (lam == 0.0 || !has_product_) return parent_.eval(s);
        if (!(lam < 1.0)) return product_.eval(s);
        return interpolate_lambda(lam, n_lam_, [&](std::size_t k) { return table_node(k).eval(s); });
    }
    // The force loop's entry: lam == 0 reads only the parent's full table (the hot path, as before the stack).
    double psi(double q, double lam) const {
        if (lam == 0.0 || !has_product_) return parent_force_.psi(q);
        return mixed_psi(q, lam);
    }
    double energy(double s, double lam) const;
    double rest_stiffness() const;
    double calibration_angle_deg() const { return angle_deg_; }
    BondLawKind kind() const { return BondLawKind::UniaxialTabulated; }
    const CubicTable& parent_table() const { return parent_; }
    const ForceTable& parent_force() const { return parent_force_; }  // psi(q, 0): the force pass's unmixed case
    const ForceTable& product_force() const { return product_force_; }  // psi(q, 1), on parent_force's grid
    bool has_product() const { return has_product_; }
    std::size_t lambda_intervals() const { return n_lam_; }
    std::size_t mixture_stack_bytes() const;
    // The force table of lambda node k in [0, lambda_intervals()] (0: parent_force, the last: product_force, both on
    // one grid; the interior nodes on the stack's own grid): what psi(q, lam) interpolates between (a vector kernel's
    // inputs, simd_kernels.hpp).
    const ForceTable& lambda_node_force(std::size_t k) const { return force_node(k); }

    // The calibration target, exposed for tests: phi on the calibration path of a lattice whose pressure at area
    // ratio a = V/V0 (from its own rest state) is p_of_ratio(a), in closed form (30 deg) or by the recursion
    // (0 deg), before spline fitting. p_of_ratio is called in grid order from s = 1 outward on the recursion's
    // side and in increasing s for 30 deg, so a stateful callable may warm-start a root finder.
    using PressureOfRatio = std::function<double(double)>;
    static std::vector<double> calibrate(const PressureOfRatio& p_of_ratio, double angle_deg, double s_min, double s_max,
                                         std::size_t intervals);
    // One phase: p_of_ratio = cold.pressure_at_ratio (any cold-curve form).
    static std::vector<double> calibrate(const thermo::ColdCurve& cold, double angle_deg, double s_min, double s_max,
                                         std::size_t intervals);

private:
    const CubicTable& table_node(std::size_t k) const {
        return k == 0 ? parent_ : k == n_lam_ ? product_ : stack_[k - 1].phi;
    }
    const ForceTable& force_node(std::size_t k) const {
        return k == 0 ? parent_force_ : k == n_lam_ ? product_force_ : stack_[k - 1].force;
    }
    double mixed_psi(double q, double lam) const {
        if (!(lam < 1.0)) return product_force_.psi(q);
        return interpolate_lambda(lam, n_lam_, [&](std::size_t k) { return force_node(k).psi(q); });
    }
    CubicTable parent_, product_;
    ForceTable parent_force_, product_force_;
    double angle_deg_ = 30.0;
    bool has_product_ = false;
    std::size_t n_lam_ = 1;
    std::vector<MixtureNode> stack_;  // nodes 1 .. N-1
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

} // namespace shockdem::dem
