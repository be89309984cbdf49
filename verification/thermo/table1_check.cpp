// thermo.table1: the shipped materials/iron.toml holds the study's Table 1 as typed in verification/table1.hpp.
// The analytic references of the suite use the typed numbers; these consistency rows make sure they describe the
// material the code runs (an edit of the material file shows up here, not as puzzling failures elsewhere).
#include "core/units.hpp"
#include "verification/registry.hpp"
#include "verification/study_material.hpp"
#include "verification/table1.hpp"

#include <fmt/format.h>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

void run(verify::CaseContext& ctx) {
    const auto& m = study_iron().material;
    // The file's strings are parsed into doubles; the typed values are the same decimal numbers, so only unit
    // conversion round-off (a few ulp) separates them.
    const auto tol = Tolerance::relative_to_reference(1e-12);
    for (const auto& [name, phase, row] : {std::tuple{"alpha", &m.parent, table1::alpha}, std::tuple{"epsilon", &m.product, table1::epsilon}}) {
        const auto& d = phase->data();
        const auto put = [&](const char* key, double file, double typed, const char* unit) {
            ctx.check(Basis::Consistency, fmt::format("{}_{}", name, key), fmt::format("{} {}: material file vs Table 1", name, key),
                      file, typed, tol, unit, "Liu et al. 2014, Table 1 (verification/table1.hpp)");
        };
        put("rho0", d.rho0_kg_m3, row.rho0, "kg/m^3");
        put("gamma0", d.gamma0, row.gamma0, "-");
        put("cv", d.cv_J_kgK, row.cv, "J/(kg K)");
        put("S0", d.S0_J_kgK, row.S0, "J/(kg K)");
        put("KT", d.KT_Pa, row.KT, "Pa");
        put("beta", d.beta, row.beta, "-");
    }
    ctx.check(Basis::Consistency, "alpha_H0", "alpha H0: material file vs Table 1", m.parent.data().H0_J_kg,
              table1::H0_alpha_J_kg, tol, "J/kg", "Liu et al. 2014, Table 1");
    ctx.check(Basis::Consistency, "T0", "reference temperature: material file vs the study's T0", m.T0_K, table1::T0_K,
              tol, "K", "Liu et al. 2014, §2.1");
}

} // namespace

void add_thermo_table1_cases(std::vector<verify::Case>& out) {
    out.push_back({"thermo.table1", "the shipped material file holds the study's Table 1 (as the references type it)", run,
                   verify::Cost{.quick_s = 0.01, .full_s = 0.01}});
}

} // namespace shockdem::verification
