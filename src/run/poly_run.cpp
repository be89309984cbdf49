#include "run/poly_run.hpp"

#include "analysis/profile.hpp"
#include "core/error.hpp"
#include "run/build_simulation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace shockdem::run {

std::vector<std::string> quick_poly_overrides() {
    return {"geometry.body_length=810um", "geometry.width=135um", "run.end_time=0.12us", "run.snapshot_interval=10ns"};
}

PolyRunResult run_polycrystal(const io::Deck& deck, const PolyOptions& o) {
    if (deck.geometry.setup != io::SetupKind::Polycrystal)
        throw InputError(fmt::format("{}: the polycrystal analysis needs geometry.setup = \"polycrystal\"", deck.file));
    PolyRunResult res;
    res.free_end_time_s = std::nan("");
    const double v = deck.geometry.impact_speed_m_s;
    res.impact_speed_m_s = v;
    const double L = deck.geometry.body_length_m, W = deck.geometry.width_m;
    double best_map = 1e300;
    std::vector<std::uint8_t> counted_by_id;  // grain-boundary statistics: 1 = counted (wall exclusion), by id
    RunOptions ro;
    ro.quiet = true;
    ro.stop_on_signal = o.stop_on_signal;
    if (o.stop_at_free_end)
        ro.stop_after_snapshot = [&res] { return !res.snapshots.empty() && res.snapshots.back().free_end_reached; };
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
            // The wall exclusion from the initial positions (the first snapshot is the initial state): everything
            // up to the wall layer's far edge plus wall_exclusion_grains mean grain sizes.
            if (sim.time() != 0.0) throw std::logic_error("run_polycrystal: the first snapshot is not the initial state");
            const auto wall_grain = static_cast<std::int32_t>(pm.grains.size());
            double edge = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                if (p.grain[i] == wall_grain) edge = std::max(edge, p.x[i] + p.radius[i]);
            res.counted_from_x_m = edge + o.wall_exclusion_grains * dem::mean_grain_size(L, W, pm.grains.size());
            counted_by_id.assign(n, 0);
            for (std::size_t i = 0; i < n; ++i)
                counted_by_id[static_cast<std::size_t>(p.id[i])] = p.x[i] >= res.counted_from_x_m;
        }
        // Element order = id order: the stepper never reorders (checked, the flags are indexed by id).
        std::vector<std::uint8_t> gb(n), counted(n);
        std::vector<double> dist(n), u(n);
        for (std::size_t i = 0; i < n; ++i) {
            const auto id = static_cast<std::size_t>(p.id[i]);
            gb[i] = pm.boundary[id];
            counted[i] = counted_by_id[id];
            dist[i] = pm.boundary_distance[id];
            u[i] = p.vx[i] + v;  // relative to the initial motion (-v): shocked material at rest has u = v
        }
        PolySnapshot s;
        s.time_s = sim.time();
        // Free end: the elements within 2 d of the rightmost centre.
        {
            double x_end = -1e300;
            for (std::size_t i = 0; i < n; ++i) x_end = std::max(x_end, p.x[i]);
            double su = 0.0;
            std::size_t k = 0;
            for (std::size_t i = 0; i < n; ++i)
                if (p.x[i] > x_end - 2.0 * sim.diameter()) {
                    su += u[i];
                    ++k;
                }
            s.free_end_reached = !res.snapshots.empty() && (res.snapshots.back().free_end_reached ||
                                                            su / static_cast<double>(std::max<std::size_t>(k, 1)) > o.free_end_level * v);
            if (s.free_end_reached && std::isnan(res.free_end_time_s)) res.free_end_time_s = s.time_s;
        }
        s.front = analysis::front_line(p.x, p.y, u, W, o.front_y_bin_m, o.front_x_bin_m, o.front_level * v);
        const double shocked_below = std::isnan(s.front.midline_m) ? 0.0 : s.front.midline_m;
        analysis::BoundaryStatisticsRegion region{shocked_below, 0.0, 0.0, o.lambda_transformed};
        // The front band is centred on the transformation front (the lambda = 0.5 line, same bins as the velocity
        // front): with second-order kinetics the velocity front runs ahead of any transformed element. Only once
        // the band lies wholly in the counted region (clear of the wall layer's interface).
        s.transformation_midline_m =
            analysis::front_line(p.x, p.y, p.lambda, W, o.front_y_bin_m, o.front_x_bin_m, o.lambda_transformed).midline_m;
        const double xt = s.transformation_midline_m;
        if (std::isfinite(xt) && xt - o.front_band_half_width_m >= res.counted_from_x_m) {
            region.band_lo = xt - o.front_band_half_width_m;
            region.band_hi = xt + o.front_band_half_width_m;
        }
        s.gb = analysis::boundary_statistics(p.x, p.lambda, gb, dist, counted, region);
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
        for (std::size_t k = 0; k < w.size() && !s.free_end_reached; ++k)
            if (w.count[k] > 0) res.windows.push_back({sim.time(), w.x_m[k], w.pressure_Pa[k], w.lambda[k]});
        const double miss = std::isnan(s.front.midline_m) || s.free_end_reached ? 1e300 : std::abs(s.front.midline_m - o.map_at_fraction * L);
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
