// shock.validation: the simulated alpha Hugoniot against (1) the alpha branch of the study's EOS (Murnaghan,
// Table 1) - the Hugoniot the study's Fig. 4 compares with experiment - and (2) the experimental Hugoniot
// points of data/iron_hugoniot_experiments.csv (shipped with the project, data/README.md) where comparable.
// A missing or unreadable data file is one FAIL row naming it: a comparison that silently disappears would
// look like a passing suite.
//
// (1) PASS/FAIL at 1 %: with the default bond law (Option A', spec §5) the lattice's uniaxial sigma_xx(V/V0)
// is the Murnaghan p(V/V0), so the simulated (us, up) must lie on the EOS's Rayleigh-line Hugoniot.
// (2) REPORT only: every experimental point in the file has up >= 0.57 km/s and P >= 21 GPa, above the
// 13 GPa alpha -> epsilon transition. Those are two-wave states whose listed Us is the Rayleigh-line speed of a
// mixed/epsilon final state; an alpha-only model cannot reproduce them by construction. The rows show by how
// much the alpha branch misses them, to compare once the transition is coupled.
#include "core/error.hpp"
#include "core/units.hpp"
#include "verification/registry.hpp"
#include "verification/shock/shock_runs.hpp"
#include "verification/study_material.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#ifndef SHOCKDEM_SOURCE_DIR
#define SHOCKDEM_SOURCE_DIR "."
#endif

namespace shockdem::verification {
namespace {

using verify::Tolerance;

struct Experiment {
    double up_km_s, us_km_s, p_GPa, v_over_v0;
    std::string source;
};

// Throws InputError naming the file (and line) when it cannot be opened, a row does not parse, or it holds no
// data rows.
std::vector<Experiment> load_experiments(const std::filesystem::path& file) {
    std::vector<Experiment> out;
    std::ifstream in(file);
    if (!in) throw InputError(fmt::format("{}: cannot open the experimental Hugoniot data", file.string()));
    std::string line;
    bool header = false;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty() || line[0] == '#') continue;
        if (!header) {
            header = true;  // porosity_m,up_km_s,us_km_s,p_GPa,compression_rho_over_rho0,v_over_v0,source
            continue;
        }
        std::vector<std::string> c;
        std::stringstream ss(line);
        std::string cell;
        for (int k = 0; k < 6 && std::getline(ss, cell, ','); ++k) c.push_back(cell);
        std::getline(ss, cell);
        if (c.size() < 6) throw InputError(fmt::format("{}:{}: expected 7 columns", file.string(), line_no));
        if (!cell.empty() && cell.front() == '"') cell = cell.substr(1, cell.size() - 2);
        try {
            out.push_back({std::stod(c[1]), std::stod(c[2]), std::stod(c[3]), std::stod(c[5]), cell});
        } catch (const std::exception&) {
            throw InputError(fmt::format("{}:{}: a number column does not parse", file.string(), line_no));
        }
    }
    if (out.empty()) throw InputError(fmt::format("{}: no data rows", file.string()));
    return out;
}

void validation(verify::CaseContext& ctx) {
    const auto& alpha = study_iron().material.parent;
    const double rho0 = alpha.data().rho0_kg_m3;
    const auto eos_curve = [&](double a) { return alpha.eos().pressure_at_ratio(a); };
    verify::DataTable table{"shock_alpha_hugoniot", "simulated alpha Hugoniot vs the study's alpha EOS",
                            {"impact_m_s", "up_km_s", "us_km_s", "sigma_xx_GPa", "v_over_v0", "us_eos_km_s", "sigma_eos_GPa"},
                            {}};
    verify::Series dem_pts{"DEM (alpha, transition off)", {}, {}, "markers"};
    for (double v : shock::rh_speeds(ctx.quick())) {
        const shock::Impact& imp = shock::impact(v, ctx.quick());
        if (imp.m.waves.size() != 1) continue;  // shock.rankine_hugoniot reports it
        const auto& w = imp.m.waves[0];
        const auto s = analysis::shock_state_on_curve(eos_curve, rho0, w.up_m_s);
        ctx.check(fmt::format("v{:.0f}/us_vs_alpha_eos", v), "shock speed vs the alpha Murnaghan Hugoniot at the same up",
                  w.us_m_s * 1e-3, s.us_m_s * 1e-3, Tolerance::relative_to_reference(0.01), "km/s",
                  "study's EOS (Table 1, alpha): Rayleigh line meets p(V) = B0[(V0/V)^beta - 1]; Option A' is calibrated "
                  "to it in uniaxial strain");
        ctx.check(fmt::format("v{:.0f}/sigma_vs_alpha_eos", v), "sigma_xx vs the alpha Murnaghan Hugoniot at the same up",
                  w.sigma_xx_Pa * 1e-9, s.sigma_Pa * 1e-9, Tolerance::relative_to_reference(0.01), "GPa",
                  "as above");
        table.rows.push_back({v, w.up_m_s * 1e-3, w.us_m_s * 1e-3, w.sigma_xx_Pa * 1e-9, w.v_over_v0, s.us_m_s * 1e-3,
                              s.sigma_Pa * 1e-9});
        dem_pts.x.push_back(w.up_m_s * 1e-3);
        dem_pts.y.push_back(w.us_m_s * 1e-3);
    }
    ctx.table(table);

    const auto file = std::filesystem::path(SHOCKDEM_SOURCE_DIR) / "data" / "iron_hugoniot_experiments.csv";
    std::vector<Experiment> exp;
    try {
        exp = load_experiments(file);
    } catch (const std::exception& e) {
        ctx.fail_with_error(e.what());  // one FAIL row naming the file; the alpha-EOS rows above still stand
    }
    verify::Series eos{"alpha EOS Hugoniot (study Table 1)", {}, {}, "line"};
    for (double up = 0.02; up <= 1.5; up += 0.02) {
        eos.x.push_back(up);
        eos.y.push_back(analysis::shock_state_on_curve(eos_curve, rho0, up * 1e3).us_m_s * 1e-3);
    }
    verify::Series exp_pts{"experiments (LASL 1980, Brown et al. 2000)", {}, {}, "markers"};
    if (!exp.empty()) {
        const auto below = std::count_if(exp.begin(), exp.end(), [](const Experiment& e) { return e.p_GPa < 13.0; });
        ctx.report("experiments/below_transition", "experimental points below the 13 GPa transition",
                   static_cast<double>(below), static_cast<double>(exp.size()), "points",
                   fmt::format("NOT COMPARABLE: {} of the {} points in {} lie below 13 GPa (the lowest is {:.1f} GPa at "
                               "up = {:.3f} km/s); the alpha-only model has no like-for-like experimental point",
                               below, exp.size(), file.filename().string(),
                               std::min_element(exp.begin(), exp.end(), [](auto& a, auto& b) { return a.p_GPa < b.p_GPa; })->p_GPa,
                               std::min_element(exp.begin(), exp.end(), [](auto& a, auto& b) { return a.up_km_s < b.up_km_s; })->up_km_s));
        // The three lowest-up points: how far the alpha branch (extrapolated into epsilon territory) is from them.
        auto sorted = exp;
        std::sort(sorted.begin(), sorted.end(), [](auto& a, auto& b) { return a.up_km_s < b.up_km_s; });
        for (std::size_t k = 0; k < std::min<std::size_t>(3, sorted.size()); ++k) {
            const auto& e = sorted[k];
            const double us = analysis::shock_state_on_curve(eos_curve, rho0, e.up_km_s * 1e3).us_m_s * 1e-3;
            ctx.report(fmt::format("experiments/up{:.3f}", e.up_km_s),
                       fmt::format("alpha-EOS Us at up = {:.3f} km/s vs experimental Rayleigh-line Us", e.up_km_s), us,
                       e.us_km_s, "km/s",
                       fmt::format("CANNOT PASS BY CONSTRUCTION: experiment at {:.1f} GPa is a two-wave alpha->epsilon state "
                                   "({}); the alpha branch is {:+.1f} % stiffer",
                                   e.p_GPa, e.source, 100.0 * (us - e.us_km_s) / e.us_km_s));
        }
        // Full size only: a DEM impact at the lowest experimental up (equal plates: v = 2 up), transition off.
        if (!ctx.quick()) {
            const auto& e = sorted.front();
            const shock::Impact& imp = shock::impact(2.0 * e.up_km_s * 1e3, false);
            if (imp.m.waves.size() == 1) {
                const auto& w = imp.m.waves[0];
                ctx.report(fmt::format("experiments/dem_up{:.3f}", e.up_km_s),
                           fmt::format("DEM (alpha only) Us at up = {:.3f} km/s vs experimental Rayleigh-line Us", w.up_m_s * 1e-3),
                           w.us_m_s * 1e-3, e.us_km_s, "km/s",
                           fmt::format("CANNOT PASS BY CONSTRUCTION: the DEM stays alpha at sigma_xx = {:.1f} GPa (one wave) where "
                                       "the experiment is a two-wave state; DEM {:+.1f} % vs experiment",
                                       w.sigma_xx_Pa * 1e-9, 100.0 * (w.us_m_s * 1e-3 - e.us_km_s) / e.us_km_s));
                dem_pts.x.push_back(w.up_m_s * 1e-3);
                dem_pts.y.push_back(w.us_m_s * 1e-3);
            }
        }
        for (const auto& e : exp) {
            exp_pts.x.push_back(e.up_km_s);
            exp_pts.y.push_back(e.us_km_s);
        }
    }
    ctx.figure({"shock_us_up", "Us-up: alpha iron, transition off", "u_p (km/s)", "U_s (km/s)", {eos, dem_pts, exp_pts},
                "Simulated alpha Hugoniot (markers) on the alpha branch of the study's EOS (line); experiments are "
                "two-wave states above the 13 GPa transition and are not comparable with an alpha-only model."});
}

} // namespace

void add_shock_validation_cases(std::vector<verify::Case>& out) {
    out.push_back({"shock.validation",
                   "simulated alpha Us-up vs the alpha branch of the study's EOS and vs experimental Hugoniot data",
                   validation});
}

} // namespace shockdem::verification
