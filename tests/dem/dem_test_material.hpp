#pragma once
// Murnaghan data of Table 1 typed in by hand (independent of the material-file loader), and small builders
// shared by the DEM tests.
#include "core/error.hpp"
#include "dem/bond_law.hpp"
#include "dem/geometry/lattice.hpp"
#include "dem/geometry/polycrystal.hpp"
#include "thermo/murnaghan.hpp"

#include <any>
#include <cmath>
#include <map>
#include <string>

namespace shockdem::test {

inline thermo::MurnaghanEos alpha_eos() { return thermo::MurnaghanEos::from_bulk_modulus(7870.0, 166e9, 4.25); }
inline thermo::MurnaghanEos epsilon_eos() { return thermo::MurnaghanEos::from_bulk_modulus(8280.0, 139.6e9, 4.4); }
// The same data as cold curves (the bond laws' input; bit-identical to the MurnaghanEos above: B0 = K_T / beta).
inline thermo::ColdCurve alpha_cold() { return thermo::ColdCurve::murnaghan(7870.0, 166e9, 4.25); }
inline thermo::ColdCurve epsilon_cold() { return thermo::ColdCurve::murnaghan(8280.0, 139.6e9, 4.4); }
inline dem::BondLawMaterial iron_eos() { return {alpha_cold(), epsilon_cold()}; }

inline dem::BondLawParams law_params(dem::BondLawKind k, double angle = 30.0) {
    dem::BondLawParams p;
    p.kind = k;
    p.calibration_angle_deg = angle;
    return p;
}

// A periodic strip of `cols` x `rows` sites of a lattice at angle 30 (rows along y) or 0, one body.
inline dem::Configuration strip(std::size_t cols, std::size_t rows, double angle, double d = 9e-6) {
    const double s3 = 1.7320508075688772;
    const double height = angle == 0.0 ? static_cast<double>(rows) * 0.5 * s3 * d : static_cast<double>(rows) * d;
    const double length = angle == 0.0 ? static_cast<double>(cols) * d : static_cast<double>(cols) * 0.5 * s3 * d;
    dem::Configuration c = dem::empty_configuration(0.0, height, true, d, d, 7870.0);
    dem::LatticeRectangle r;
    r.length = length;
    r.height = height;
    r.diameter = d;
    r.angle_deg = angle;
    dem::add_lattice_rectangle(c, r);
    dem::form_bonds(c);
    return c;
}

// The element nearest the middle of the configuration in x (first such in storage order): an interior element.
inline std::size_t central_element(const dem::Particles& p) {
    double lo = p.x[0], hi = p.x[0];
    for (double x : p.x) { lo = x < lo ? x : lo; hi = x > hi ? x : hi; }
    const double mid = 0.5 * (lo + hi);
    std::size_t best = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (std::abs(p.x[i] - mid) < std::abs(p.x[best] - mid)) best = i;
    return best;
}

// Stores every state array by name (a checkpoint in memory: Simulation::visit_state), or restores them.
struct MemoryCheckpoint {
    std::map<std::string, std::any> data;
    bool reading = false;
    template <class T>
    void operator()(const char* name, T& v) {
        if (reading) v = std::any_cast<T>(data.at(name));
        else data[name] = v;
    }
};

// A small polycrystal (4 grains, 400 x 126 um, d = 9 um: the wall layer tiles the period) moving into the wall at
// 700 m/s: unequal radii, grain-boundary gaps, a few thousand elements.
inline dem::PolycrystalParams small_polycrystal_params() {
    dem::PolycrystalParams q;
    q.length = 400e-6;
    q.width = 126e-6;  // 14 d
    q.grains = 4;
    q.seed = 3;
    q.density = 7870.0;
    q.impact_speed = 700.0;
    return q;
}

} // namespace shockdem::test
