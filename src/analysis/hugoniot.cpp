#include "analysis/hugoniot.hpp"

#include "core/error.hpp"
#include "numerics/brent_root.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::analysis {

ShockMeasurement measure_shock(const std::vector<Profile>& profiles, const ShockOptions& opt) {
    ShockMeasurement m;
    std::vector<WaveProfile> valid;
    for (const auto& p : profiles) {
        if (p.time_s <= opt.t_min_s) continue;
        WaveProfile w = find_fronts(p, opt.fronts);
        if (!w.plateaus.empty() && w.waves() > 0) valid.push_back(std::move(w));
    }
    if (valid.empty()) {
        m.note = "no snapshot shows a wave running into undisturbed material";
        return m;
    }
    // Once the leading wave reaches the body's far face, the face moves off (a free face at about twice the particle
    // velocity) and the rightmost plateau is no longer the state at rest: the snapshots from there on are left out.
    // The state at rest is the earliest valid snapshot's (the wave has just started); a later one keeps it within
    // the plateau flatness (flat_fraction of its own velocity range).
    {
        const double u_rest = valid.front().plateaus.front().up_m_s;
        std::size_t keep = valid.size();
        for (std::size_t k = 0; k < valid.size(); ++k) {
            double lo = u_rest, hi = u_rest;
            for (const auto& pl : valid[k].plateaus) {
                lo = std::min(lo, pl.up_m_s);
                hi = std::max(hi, pl.up_m_s);
            }
            if (std::abs(valid[k].plateaus.front().up_m_s - u_rest) > opt.fronts.flat_fraction * (hi - lo)) {
                keep = k;
                break;
            }
        }
        if (keep < valid.size()) {
            m.snapshots_past_far_face = static_cast<int>(valid.size() - keep);
            valid.resize(keep);
        }
        if (valid.empty()) return m;
    }
    const std::size_t n_waves = valid.back().waves();
    std::vector<const WaveProfile*> used;
    for (const auto& w : valid)
        if (w.waves() == n_waves) used.push_back(&w);
    m.snapshots_used = static_cast<int>(used.size());
    m.t_first_s = used.front()->time_s;
    m.t_last_s = used.back()->time_s;
    if (static_cast<int>(used.size()) < opt.min_snapshots)
        m.note = fmt::format("only {} snapshots show {} wave(s); speeds are unreliable", used.size(), n_waves);
    // Plateau states: the last third of the fitted window, when the waves are furthest apart.
    const std::size_t tail = std::max<std::size_t>(1, used.size() / 3);
    for (std::size_t k = 0; k < n_waves; ++k) {
        WaveState s;
        std::vector<double> t, x;
        for (const auto* w : used) {
            t.push_back(w->time_s);
            x.push_back(w->fronts[k].x_m);
        }
        s.fit = fit_line(t, x);
        // Speed relative to the undisturbed material (which moves at -v in a wall impact), as the jump
        // conditions from that state need it; the lab-frame speed is fit.speed.
        double u_ahead = 0;
        for (const auto* w : used) u_ahead += w->plateaus[0].up_m_s;
        s.us_m_s = s.fit.speed - u_ahead / static_cast<double>(used.size());
        double up = 0, sig = 0, rho = 0, pr = 0, lam = 0, T = 0, dev = 0;
        for (std::size_t q = used.size() - tail; q < used.size(); ++q) {
            const auto& pl = used[q]->plateaus;
            up += pl[k + 1].up_m_s - pl[0].up_m_s;
            sig += pl[k + 1].sigma_xx_Pa - pl[0].sigma_xx_Pa;
            rho += pl[k + 1].density_kg_m3;
            pr += pl[k + 1].pressure_Pa;
            dev += pl[k + 1].sigma_xx_Pa - pl[k + 1].pressure_Pa;
            lam += pl[k + 1].lambda;
            T += pl[k + 1].temperature_K;
        }
        const double nt = static_cast<double>(tail);
        s.up_m_s = up / nt;
        s.sigma_xx_Pa = sig / nt;
        s.v_over_v0 = opt.rho0_kg_m3 / (rho / nt);
        s.pressure_Pa = pr / nt;
        s.deviator_Pa = dev / nt;
        s.lambda = lam / nt;
        s.temperature_K = T / nt;
        m.waves.push_back(s);
    }
    m.final_state = m.waves.back();
    if (n_waves > 1)
        m.final_state.us_m_s = m.final_state.sigma_xx_Pa / (opt.rho0_kg_m3 * m.final_state.up_m_s);
    return m;
}

RayleighState shock_state_on_curve(const std::function<double(double)>& sigma_of_a, double rho0, double up, double a_min) {
    const double target = rho0 * up * up;
    auto f = [&](double a) { return sigma_of_a(a) * (1.0 - a) - target; };
    const auto a = numerics::brent_root(f, a_min, 1.0 - 1e-12, {0.0, 1e-14});
    if (!a)
        throw SolverError(fmt::format("no shock state with u_p = {:.4g} m/s on the static curve between V/V0 = {} and 1",
                                      up, a_min));
    RayleighState r;
    r.v_over_v0 = *a;
    r.sigma_Pa = sigma_of_a(*a);
    r.us_m_s = up / (1.0 - *a);
    return r;
}

} // namespace shockdem::analysis
