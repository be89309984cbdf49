#include "run/poly_run.hpp"

#include "analysis/profile.hpp"
#include "core/error.hpp"
#include "run/build_simulation.hpp"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace shockdem::run {

std::vector<std::string> quick_poly_overrides() {
    return {"geometry.body_length=810um", "geometry.width=135um", "run.end_time=0.12us", "run.snapshot_interval=10ns"};
}

PolyRunResult run_polycrystal(const io::Deck& deck, const PolyOptions& o) {
    if (deck.geometry.setup != io::SetupKind::Polycrystal)
        throw InputError(fmt::format("{}: the polycrystal analysis needs geometry.setup = \"polycrystal\"", deck.file));
    PolyRunResult res;
    const double v = deck.geometry.impact_speed_m_s;
    res.impact_speed_m_s = v;
    const double L = deck.geometry.body_length_m, W = deck.geometry.width_m;
    double best_map = 1e300;
    RunOptions ro;
    ro.quiet = true;
    ro.on_snapshot = [&](const BuiltSimulation& b) {
        const dem::Simulation& sim = *b.sim;
        const auto& p = sim.particles();
        const auto& pm = *b.polycrystal;
        const std::size_t n = p.size();
        if (res.elements == 0) {
            res.elements = n;
            res.fillers = pm.fillers;
            res.grains = pm.grains.size();
            for (auto f : pm.boundary) res.boundary_elements += f;
        }
        // Element order = id order: the stepper never reorders (checked, the flags are indexed by id).
        std::vector<std::uint8_t> gb(n);
        std::vector<double> dist(n), u(n);
        for (std::size_t i = 0; i < n; ++i) {
            const auto id = static_cast<std::size_t>(p.id[i]);
            gb[i] = pm.boundary[id];
            dist[i] = pm.boundary_distance[id];
            u[i] = p.vx[i] + v;  // relative to the initial motion (-v): shocked material at rest has u = v
        }
        PolySnapshot s;
        s.time_s = sim.time();
        s.front = analysis::front_line(p.x, p.y, u, W, o.front_y_bin_m, o.front_x_bin_m, o.front_level * v);
        const double shocked_below = std::isnan(s.front.midline_m) ? 0.0 : s.front.midline_m;
        s.gb = analysis::boundary_statistics(p.x, p.lambda, gb, dist, shocked_below, o.lambda_transformed);
        double mlam = 0.0, mtot = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            mlam += p.mass[i] * p.lambda[i];
            mtot += p.mass[i];
        }
        s.transformed_fraction = mlam / mtot;
        const dem::ElementDiagnostics diag = sim.element_diagnostics();
        std::vector<double> density(n);
        for (std::size_t i = 0; i < n; ++i) density[i] = p.mass[i] / (p.cell_area[i] * diag.J[i] * sim.thickness());
        const analysis::ElementColumns cols{p.x, p.vx, p.mass, diag.sxx, density, diag.pressure, p.lambda, p.temperature};
        const analysis::Profile w = analysis::bin_along_x(cols, o.window_m, sim.time());
        for (std::size_t k = 0; k < w.size(); ++k)
            if (w.count[k] > 0) res.windows.push_back({sim.time(), w.x_m[k], w.pressure_Pa[k], w.lambda[k]});
        const double miss = std::isnan(s.front.midline_m) ? 1e300 : std::abs(s.front.midline_m - o.map_at_fraction * L);
        if (miss < best_map) {
            best_map = miss;
            PolyMaps& m = res.maps;
            m.time_s = sim.time();
            m.midline_m = s.front.midline_m;
            m.x = p.x;
            m.y = p.y;
            m.radius = p.radius;
            m.lambda = p.lambda;
            m.pressure_Pa = diag.pressure;
            m.grain.assign(p.grain.begin(), p.grain.end());
            m.boundary.assign(gb.begin(), gb.end());
        }
        res.snapshots.push_back(std::move(s));
    };
    const auto t0 = std::chrono::steady_clock::now();
    try {
        res.run = run_deck(deck, ro);
    } catch (const SolverError& e) {
        res.failure = fmt::format("stopped after t = {:.4g} ns: {}", res.snapshots.empty() ? 0.0 : res.snapshots.back().time_s * 1e9,
                                  e.what());
    }
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

} // namespace shockdem::run
