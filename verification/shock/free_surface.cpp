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

FreeSurfaceReference murnaghan_release(double up) {
    const auto& m = table1::alpha;
    const double V0 = m.V0();
    // Rayleigh line from rest meets the curve: p(a) (1 - a) V0 = up^2.
    const auto a = numerics::brent_root([&](double x) { return m.pressure_at_ratio(x) * (1.0 - x) * V0 - up * up; }, 0.5,
                                        1.0 - 1e-12, {0.0, 1e-15});
    if (!a) throw SolverError("shock.free_surface: the Rayleigh line does not meet the Murnaghan curve");
    // integral_{a_H}^{1} sqrt(-dp/da / V0) da V0 ... in V: sqrt(-dp/dV) dV with dp/dV = -beta B0 a^(-beta - 1) / V0,
    // by composite Simpson on 4000 intervals (the integrand is smooth: error ~1e-13 relative).
    const auto f = [&](double x) { return std::sqrt(m.beta * m.B0() * std::pow(x, -m.beta - 1.0) / V0) * V0; };
    const int n = 4000;
    const double h = (1.0 - *a) / n;
    double s = f(*a) + f(1.0);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4.0 : 2.0) * f(*a + k * h);
    return {*a, up / (1.0 - *a), up + s * h / 3.0};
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
    // The rise: the first sample above half the reference plateau (linearly interpolated), then the plateau from 150 ns on.
    std::size_t k = 1;
    while (k < rec.size() && rec[k].u_m_s < 0.5 * ref.u_fs) ++k;
    if (k == rec.size()) {
        ctx.fail_with_error(fmt::format("{} m/s: the free face never moved (max u_fs below {:.1f} m/s)", v, 0.5 * ref.u_fs));
        return;
    }
    std::vector<double> plateau;
    for (std::size_t j = k; j < rec.size(); ++j)
        if (rec[j].t_s > rec[k].t_s + 150e-9) plateau.push_back(rec[j].u_m_s);
    if (plateau.size() < 20) {
        ctx.fail_with_error(fmt::format("{} m/s: only {} samples after the rise: the run ends too early", v, plateau.size()));
        return;
    }
    std::nth_element(plateau.begin(), plateau.begin() + static_cast<std::ptrdiff_t>(plateau.size() / 2), plateau.end());
    const double u_fs = plateau[plateau.size() / 2];
    // Half-crossing time of the measured plateau (one more pass: the threshold is the measured level's half).
    std::size_t j = 1;
    while (j < rec.size() && rec[j].u_m_s < 0.5 * u_fs) ++j;
    const double w = (0.5 * u_fs - rec[j - 1].u_m_s) / (rec[j].u_m_s - rec[j - 1].u_m_s);
    const double t_arr = rec[j - 1].t_s + w * (rec[j].t_s - rec[j - 1].t_s);
    // The shock starts at the impact plane, half a column spacing before the target's first column (the flyer's lattice
    // continues into the target's), and runs to the face layer's initial x.
    const double d = 9e-6, pitch = 0.5 * std::sqrt(3.0) * d;
    const double target_len = ctx.quick() ? 2500e-6 : 6400e-6;
    const double x_face0 = rec.front().x_m;
    const double x_impact = x_face0 - (std::floor(target_len / pitch - 1e-9) - 0.5) * pitch;
    const double t_ref = (x_face0 - x_impact) / ref.us;
    const std::string where = fmt::format("{} m/s symmetric impact, {} elements, {} samples on the plateau (median), face "
                                          "layer at x0 = {:.1f} um",
                                          v, imp.particles, plateau.size(), x_face0 * 1e6);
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
}

} // namespace

void add_shock_free_surface_cases(std::vector<verify::Case>& out) {
    out.push_back({"shock.free_surface",
                   "rear free-surface velocity of the alpha flyer at 500 m/s: plateau and arrival against the Murnaghan "
                   "curve's release (analytic)",
                   free_surface, verify::Cost{.quick_s = 1.0, .full_s = 2.0}});
}

} // namespace shockdem::verification
