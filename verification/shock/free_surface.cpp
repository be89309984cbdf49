// shock.free_surface (issue 19, item 1): the rear free-surface velocity of the study's alpha flyer plate (cases/
// flyer_alpha.toml, 500 m/s, transition off) against the analytic answer of its own curve. With Option A' the
// lattice's uniaxial sigma_xx(V) is the alpha Murnaghan p(V) = B0 [(V0/V)^beta - 1] of Table 1 (typed in here,
// verification/table1.hpp), loading and unloading alike (no thermal term in the study's cold model). A symmetric
// impact gives up = v/2; the shock state lies where the Rayleigh line meets the curve, p(V_H) (V0 - V_H) = up^2; at the
// free face the release is a simple wave along the same curve, so the face moves at
//     u_fs = up + integral_{V_H}^{V0} sqrt(-dp/dV) dV        (the Riemann invariant; = 2 up for a linear curve),
// and the shock reaches the face after target_length / Us, Us = up V0 / (V0 - V_H) (analytic basis).
// Measured: the median of the face's velocity record (run.surface_every = 5 steps, ~1 ns) after the rise, and the
// time it crosses half the plateau. Tolerance 1 % (the issue's): the plateau rings with the lattice's damped
// dispersion (a few m/s), and the half-crossing time is good to about one rise time (~2 d / Us ~ 4 ns of 1.3 us).
// With the transition on (cases/flyer_plate.toml, 1000 m/s, a 3 mm target): the P1 arrival against the target's
// thickness over P1's measured speed, and the P1 plateau against up1 + the release integral from P1's measured state
// (consistency rows: both references take the run's own wave measurement); P2's arrival against thickness / Us2 and the
// final face velocity against v are REPORT rows: P1's reflection from the face meets P2 inside the target (at ~2.3 mm
// here) and P2 runs on into released material, so it arrives earlier than thickness / Us2.
#include "verification/registry.hpp"
#include "verification/shock/shock_runs.hpp"
#include "verification/table1.hpp"
#include "core/error.hpp"
#include "numerics/brent_root.hpp"
#include "run/runner.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

struct FreeSurfaceReference {
    double a_H, us, u_fs;  // V_H / V0, shock speed [m/s], free-surface velocity [m/s]
};

// The simple-wave release along the alpha Murnaghan curve from V_H/V0 = a to V0: integral sqrt(-dp/dV) dV (composite
// Simpson on 4000 intervals: the integrand is smooth, error ~1e-13 relative).
double murnaghan_release_integral(double a) {
    const auto& m = table1::alpha;
    const double V0 = m.V0();
    const auto f = [&](double x) { return std::sqrt(m.beta * m.B0() * std::pow(x, -m.beta - 1.0) / V0) * V0; };
    const int n = 4000;
    const double h = (1.0 - a) / n;
    double s = f(a) + f(1.0);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(a + k * h);
    return s * h / 3.0;
}

FreeSurfaceReference murnaghan_release(double up) {
    const auto& m = table1::alpha;
    const double V0 = m.V0();
    // Rayleigh line from rest meets the curve: p(a) (1 - a) V0 = up^2.
    const auto a = numerics::brent_root([&](double x) { return m.pressure_at_ratio(x) * (1.0 - x) * V0 - up * up; }, 0.5,
                                        1.0 - 1e-12, {0.0, 1e-15});
    if (!a) throw SolverError("shock.free_surface: the Rayleigh line does not meet the Murnaghan curve");
    return {*a, up / (1.0 - *a), up + murnaghan_release_integral(*a)};
}

// The time the record first crosses `level` from below (linear interpolation), from sample `from` on; NaN if never.
double crossing_time(const std::vector<analysis::FreeSurfaceSample>& rec, double level, std::size_t from = 1) {
    for (std::size_t j = std::max<std::size_t>(from, 1); j < rec.size(); ++j)
        if (rec[j - 1].u_m_s < level && rec[j].u_m_s >= level) {
            const double w = (level - rec[j - 1].u_m_s) / (rec[j].u_m_s - rec[j - 1].u_m_s);
            return rec[j - 1].t_s + w * (rec[j].t_s - rec[j - 1].t_s);
        }
    return std::nan("");
}
// Median of the record over [t0, t1].
double median_over(const std::vector<analysis::FreeSurfaceSample>& rec, double t0, double t1) {
    std::vector<double> v;
    for (const auto& r : rec)
        if (r.t_s >= t0 && r.t_s <= t1) v.push_back(r.u_m_s);
    if (v.empty()) return std::nan("");
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
}

// The transforming target: cases/flyer_plate.toml at 1000 m/s, 1.5 mm flyer, 3 mm target, to 1.1 us (P1 reaches the
// face at ~0.6 us, P2 at ~0.93 us; the flyer's release only after 1.1 us).
void two_wave_record(verify::CaseContext& ctx) {
    const double v = 1000.0, target_len = 3000e-6, d = 9e-6, pitch = 0.5 * std::sqrt(3.0) * d;
    const auto& imp = cached_impact("flyer_plate.toml", v,
                                    {"geometry.flyer_length=1500um", "geometry.target_length=3000um", "run.end_time=1.1us",
                                     "run.snapshot_interval=50ns"});
    const auto& rec = imp.surface;
    if (imp.m.waves.size() != 2 || rec.size() < 10) {
        ctx.fail_with_error(fmt::format("{} m/s (transition on): expected two waves and a face record, got {} waves, {} samples",
                                        v, imp.m.waves.size(), rec.size()));
        return;
    }
    const auto& w1 = imp.m.waves[0];
    const auto& w2 = imp.m.waves[1];
    const double x_face0 = rec.front().x_m;
    const double travel = (std::floor(target_len / pitch - 1e-9) - 0.5) * pitch;  // impact plane to the face layer
    // P1: rise through half of 2 up1, plateau from 30 ns after it until P2 starts (its half-way crossing minus 30 ns).
    const double t1 = crossing_time(rec, w1.up_m_s);
    const double a1 = w1.v_over_v0;
    const double u1_ref = w1.up_m_s + murnaghan_release_integral(a1);
    const double t2 = crossing_time(rec, 0.5 * (u1_ref + v));
    if (!std::isfinite(t1) || !std::isfinite(t2)) {
        ctx.fail_with_error(fmt::format("{} m/s: the face record shows no P1 and P2 rise (P1 at {}, P2 at {})", v, t1, t2));
        return;
    }
    const double u1 = median_over(rec, t1 + 30e-9, t2 - 30e-9);
    const double u_end = median_over(rec, t2 + 60e-9, rec.back().t_s);
    const std::string where = fmt::format("{} m/s, 3 mm target, face layer at x0 = {:.1f} um, {:.1f} um from the impact plane",
                                          v, x_face0 * 1e6, travel * 1e6);
    ctx.check(Basis::Consistency, "p1_arrival", "P1 arrival at the free face vs thickness / P1's measured speed", t1 * 1e9,
              travel / w1.us_m_s * 1e9, Tolerance::relative_to_reference(0.01), "ns",
              fmt::format("P1 Us = {:.4g} km/s measured in the target's profiles; {}", w1.us_m_s * 1e-3, where));
    ctx.check(Basis::Consistency, "p1_plateau", "P1 free-surface plateau vs up1 + the release integral from P1's state",
              u1, u1_ref, Tolerance::relative_to_reference(0.01), "m/s",
              fmt::format("up1 = {:.4g} m/s, V/V0 = {:.5f} measured; the release along the alpha Murnaghan curve (alpha "
                          "throughout: P1 is below the forward threshold); 2 up1 = {:.4g} m/s",
                          w1.up_m_s, a1, 2.0 * w1.up_m_s));
    const double us2_lab = w2.fit.speed;  // the front's lab-frame speed (P2 runs into the P1 state)
    ctx.report("p2_arrival", "P2 arrival at the free face vs thickness / P2's lab speed (no interaction)", t2 * 1e9,
               travel / us2_lab * 1e9, "ns",
               fmt::format("P2 lab speed {:.4g} km/s; P1's reflection from the face meets P2 inside the target and P2 "
                           "runs on into released alpha, so it arrives earlier than thickness / Us2",
                           us2_lab * 1e-3));
    ctx.report("final", "face velocity behind P2 vs the impact speed (2 up)", u_end, v, "m/s",
               "2 up of the final state; the release of the transformed state runs through the reverse transformation");
    verify::Series s{"face layer's mean x velocity (cases/flyer_plate.toml, transition on)", {}, {}, "line"};
    for (const auto& r : rec) {
        s.x.push_back(r.t_s * 1e9);
        s.y.push_back(r.u_m_s);
    }
    ctx.figure({"free_surface_two_wave_1000", "rear free-surface velocity, transforming target at 1000 m/s", "t (ns)",
                "u_fs (m/s)", {s}, "P1 (alpha) plateau, then P2 (the transformation wave) after meeting P1's reflection."});
}

void free_surface(verify::CaseContext& ctx) {
    const double v = 500.0;
    // Full: the study's 6.4 mm plates to 1.8 us (the shock reaches the face at ~1.3 us; the flyer's release only at
    // ~3.5 us). Quick: 1.5 / 2.5 mm plates to 0.9 us (face reached at ~0.51 us, the release at ~1.0 us).
    const std::vector<std::string> sets =
        ctx.quick() ? std::vector<std::string>{"geometry.flyer_length=1500um", "geometry.target_length=2500um", "run.end_time=0.9us",
                                               "run.snapshot_interval=50ns"}
                    : std::vector<std::string>{"run.end_time=1.8us"};
    const auto& imp = cached_impact("flyer_alpha.toml", v, sets);
    const auto& rec = imp.surface;
    if (rec.size() < 10) {
        ctx.fail_with_error(fmt::format("{} m/s: the run kept {} free-surface samples", v, rec.size()));
        return;
    }
    const FreeSurfaceReference ref = murnaghan_release(0.5 * v);
    // The rise through half the reference plateau, then the plateau's median from 150 ns after it.
    const double t_rise = crossing_time(rec, 0.5 * ref.u_fs);
    if (!std::isfinite(t_rise)) {
        ctx.fail_with_error(fmt::format("{} m/s: the free face never moved (max u_fs below {:.1f} m/s)", v, 0.5 * ref.u_fs));
        return;
    }
    const double t_plateau = t_rise + 150e-9;
    const auto n_plateau = std::count_if(rec.begin(), rec.end(), [&](const auto& r) { return r.t_s >= t_plateau; });
    if (n_plateau < 20) {
        ctx.fail_with_error(fmt::format("{} m/s: only {} samples after the rise: the run ends too early", v, n_plateau));
        return;
    }
    const double u_fs = median_over(rec, t_plateau, rec.back().t_s);
    // Half-crossing time of the measured plateau (the threshold is the measured level's half).
    const double t_arr = crossing_time(rec, 0.5 * u_fs);
    // The shock starts at the impact plane, half a column spacing before the target's first column (the flyer's lattice
    // continues into the target's), and runs to the face layer's initial x.
    const double d = 9e-6, pitch = 0.5 * std::sqrt(3.0) * d;
    const double target_len = ctx.quick() ? 2500e-6 : 6400e-6;
    const double x_face0 = rec.front().x_m;
    const double x_impact = x_face0 - (std::floor(target_len / pitch - 1e-9) - 0.5) * pitch;
    const double t_ref = (x_face0 - x_impact) / ref.us;
    const std::string where = fmt::format("{} m/s symmetric impact, {} elements, {} samples on the plateau (median), face "
                                          "layer at x0 = {:.1f} um",
                                          v, imp.particles, n_plateau, x_face0 * 1e6);
    ctx.check(Basis::Analytic, "u_fs", "free-surface velocity plateau vs up + the release integral along the alpha Murnaghan curve",
              u_fs, ref.u_fs, Tolerance::relative_to_reference(0.01), "m/s",
              fmt::format("up = v/2 = {:.1f} m/s, V_H/V0 = {:.6f}; 2 up = {:.1f} m/s; {}", 0.5 * v, ref.a_H, v, where));
    ctx.check(Basis::Analytic, "arrival", "shock arrival at the free face (half the plateau) vs travel / Us of the Murnaghan Hugoniot",
              t_arr * 1e9, t_ref * 1e9, Tolerance::relative_to_reference(0.01), "ns",
              fmt::format("Us = {:.2f} m/s over {:.1f} um from the impact plane", ref.us, (x_face0 - x_impact) * 1e6));
    verify::Series s{"face layer's mean x velocity (cases/flyer_alpha.toml)", {}, {}, "line"};
    for (const auto& r : rec) {
        s.x.push_back(r.t_s * 1e9);
        s.y.push_back(r.u_m_s);
    }
    verify::Series plateau_ref{"up + release integral (Murnaghan, analytic)", {rec.front().t_s * 1e9, rec.back().t_s * 1e9},
                               {ref.u_fs, ref.u_fs}, "line"};
    ctx.figure({"free_surface_alpha_500", "rear free-surface velocity, alpha flyer plate at 500 m/s", "t (ns)", "u_fs (m/s)",
                {s, plateau_ref}, "The record surface_velocity.csv keeps; the reference plateau is analytic."});
    two_wave_record(ctx);
}

} // namespace

void add_shock_free_surface_cases(std::vector<verify::Case>& out) {
    out.push_back({"shock.free_surface",
                   "rear free-surface velocity of the alpha flyer at 500 m/s: plateau and arrival against the Murnaghan "
                   "curve's release (analytic); a transforming target's P1 and P2 at the face",
                   free_surface, verify::Cost{.quick_s = 5.0, .full_s = 6.0}});
}

} // namespace shockdem::verification
