// poly.single_crystal: the polycrystal set-up with one grain in the flyer plates' orientation (close-packed rows
// along y, no fillers) moving at v into the rigid mirror wall must reproduce the coupled flyer plate at 2 v: a
// symmetric impact at 2 v brings both plates to u = v in the lab, i.e. the same jump up = v from the state ahead,
// so every Hugoniot column (each wave's Us, up, sigma_xx, V/V0, lambda, T) must agree. The wall is a symmetry
// plane (each element meets its mirror image), so the only differences are the impact plane's local structure
// and the snapshot timing; < 1 % is the issue's requirement.
#include "io/deck.hpp"
#include "run/runner.hpp"
#include "verification/poly/poly_models.hpp"
#include "verification/registry.hpp"
#include "verification/transition/transition_runs.hpp"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

constexpr double kWallSpeed = 500.0;  // the flyer plate at 1000 m/s: a shock and a transformation wave

void run(verify::CaseContext& ctx) {
    const bool quick = ctx.quick();
    const auto& flyer = transition::impact(2.0 * kWallSpeed, quick);
    // The quick flyer-plate target is 2.5 mm run to 0.45 us (run::quick_plate_overrides), the full one 6.4 mm to
    // 1 us: the wall body gets the target's length and the same schedule, so the same snapshots are fitted. The
    // rest as in cases/flyer_plate.toml (d, h, width 27 um, bond law, damping, kinetics, Courant number).
    const std::string deck_text = fmt::format(R"(
[material]
file = "materials/iron.toml"
phase = "alpha"
transition = true
[transition]
kinetics_order = 1
tau = "d_over_vm"
[geometry]
setup = "polycrystal"
element_diameter = "9 um"
thickness = "9 um"
width = "27 um"
body_length = "{}"
impact_speed = "{} m/s"
[grains]
count = 1
angle_deg = 30
[bond_law]
model = "uniaxial_tabulated"
calibration = "rows_along_y"
damping_ratio = 0.1
[boundary]
left = "wall"
wall = "mirror"
[run]
end_time = "{}"
courant = 0.1
snapshot_interval = "{}"
checkpoint_every = 2000
profile_bin = "27 um"
)",
                                              quick ? "2500 um" : "6400 um", kWallSpeed, quick ? "0.45 us" : "1 us",
                                              quick ? "25 ns" : "50 ns");
    const io::Deck deck = io::load_deck_string(deck_text, "poly.single_crystal deck",
                                               std::filesystem::path(poly::deck_path("poly_coarse")).parent_path().parent_path());
    const run::MeasuredRun wall = run::run_and_measure(deck);
    const auto& a = wall.shock;
    const auto& b = flyer.m;
    if (a.waves.size() != b.waves.size())
        throw std::runtime_error(fmt::format("wall impact shows {} waves, the flyer plate {}", a.waves.size(), b.waves.size()));
    const Tolerance tol = Tolerance::relative_to_reference(0.01);
    const std::string note = fmt::format("flyer plate at {} m/s (cases/flyer_plate.toml), same up", 2 * kWallSpeed);
    for (std::size_t w = 0; w < a.waves.size(); ++w) {
        const auto& x = a.waves[w];
        const auto& y = b.waves[w];
        const std::string p = fmt::format("P{}", w + 1);
        ctx.check(Basis::Consistency, p + "_us", p + " Us: one-grain wall impact at v vs flyer plate at 2v", x.us_m_s * 1e-3, y.us_m_s * 1e-3, tol, "km/s", note);
        ctx.check(Basis::Consistency, p + "_up", p + " up", x.up_m_s * 1e-3, y.up_m_s * 1e-3, tol, "km/s", note);
        ctx.check(Basis::Consistency, p + "_sigma_xx", p + " sigma_xx", x.sigma_xx_Pa * 1e-9, y.sigma_xx_Pa * 1e-9, tol, "GPa", note);
        ctx.check(Basis::Consistency, p + "_v_over_v0", p + " V/V0", x.v_over_v0, y.v_over_v0, tol, "", note);
        ctx.check(Basis::Consistency, p + "_T", p + " T", x.temperature_K, y.temperature_K, tol, "K", note);
        // lambda is 0 behind the shock: compare it absolutely at 1 % of full transformation.
        ctx.check(Basis::Consistency, p + "_lambda", p + " lambda", x.lambda, y.lambda, Tolerance::absolute(0.01), "", note);
    }
}

} // namespace

void add_poly_single_crystal_cases(std::vector<verify::Case>& out) {
    out.push_back({"poly.single_crystal", "one-grain polycrystal set-up into the wall at v vs the coupled flyer plate at 2v",
                   [](verify::CaseContext& c) { run(c); }, verify::Cost{.quick_s = 0.3, .full_s = 1.3}});
}

} // namespace shockdem::verification
