#pragma once
// The mixture Newton of thermo/mixture.hpp (mixture_pressure_newton with each phase's volume from a HermiteTable<2>
// of V_parent(p), V_product(p)) for many elements at once: eight lanes of AVX-512, the scalar iteration's operations
// in its order (compiled with -ffp-contract=off, src/CMakeLists.txt), so every lane gives the scalar solve's bits.
// The coupling solves two mixtures per mixed element and step; each solve is a chain of dependent table lookups,
// divisions and updates, so one element at a time leaves the core waiting (docs/performance.md): eight chains run
// side by side here.
//
// Scope: two Murnaghan phases (their bulk modulus at p is a product, no volume needed), 0 < lambda < 1, V > 0. A lane
// whose iterate leaves the table's range (where the scalar solve takes the closed-form volume) is returned as
// `kScalar`: the caller solves it with the scalar code from the same start, which then gives its bits too.
#include "numerics/hermite_table.hpp"
#include "thermo/mixture.hpp"

#include <cstddef>
#include <cstdint>

namespace shockdem::thermo {

enum class MixtureLane : std::int8_t { kFailed = 0, kConverged = 1, kScalar = -1 };

// The volumes callback of mixture_pressure_newton from a table of V_parent(p), V_product(p): the table where it holds,
// each phase's own volume (closed form or Brent) elsewhere. With it the scalar solve is what the batch reproduces.
inline auto tabulated_volumes(const numerics::HermiteTable<2>& table, const MixturePhase& parent,
                              const MixturePhase& product) {
    return [&table, &parent, &product](double p_Pa, double& V_parent, double& V_product) {
        if (table.contains(p_Pa)) {
            const auto v = table(p_Pa);
            V_parent = v[0];
            V_product = v[1];
        } else {
            V_parent = parent.volume(p_Pa);
            V_product = product.volume(p_Pa);
        }
    };
}

// True when the batch runs here (an AVX-512 CPU, both phases Murnaghan); otherwise the caller solves each element
// with mixture_pressure_newton.
bool mixture_batch_available(const MixturePhase& parent, const MixturePhase& product);

// For k < count: p_out[k], status[k] of mixture_pressure_newton(parent, product, V[k], lambda[k], p_start[k],
// tabulated_volumes(table, parent, product)) for the table of `volumes`. Requires mixture_batch_available().
void mixture_pressure_batch(const MixturePhase& parent, const MixturePhase& product,
                            const numerics::HermiteTable<2>::View& volumes, std::size_t count, const double* V,
                            const double* lambda, const double* p_start, double* p_out, MixtureLane* status);

} // namespace shockdem::thermo
