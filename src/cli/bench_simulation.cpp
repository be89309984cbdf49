#include "cli/bench_simulation.hpp"

#include "ranks/ranks.hpp"

#include <bit>
#include <utility>

namespace shockdem::cli {

BenchSimulation make_bench_simulation(dem::Configuration whole, const dem::BondLawMaterial& material,
                                      const dem::SimulationParams& params) {
    BenchSimulation b;
    if (ranks::distributed()) {
        b.domain = std::make_unique<ranks::SlabDomain>(whole);
        dem::Configuration mine = b.domain->owned_configuration(whole);
        whole = dem::Configuration{};  // the whole model is no longer needed
        b.sim = std::make_unique<dem::Simulation>(std::move(mine), material, params, b.domain.get());
    } else {
        b.sim = std::make_unique<dem::Simulation>(std::move(whole), material, params);
    }
    return b;
}

std::uint64_t state_digest(const BenchSimulation& b, bool with_model) {
    const dem::Particles& p = b.sim->particles();
    const auto* owned = b.domain ? &b.domain->owned() : nullptr;
    const auto mix = [](std::uint64_t z) {  // splitmix64's finaliser
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        return z ^ (z >> 31);
    };
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (owned && !(*owned)[i]) continue;
        std::uint64_t h = mix(static_cast<std::uint64_t>(p.id[i]));
        for (const double v : {p.x[i], p.y[i], p.vx[i], p.vy[i], p.fx[i], p.fy[i]}) h = mix(h ^ std::bit_cast<std::uint64_t>(v));
        if (with_model)
            for (const double v : {p.lambda[i], p.temperature[i], p.pressure[i]}) h = mix(h ^ std::bit_cast<std::uint64_t>(v));
        sum += h;
    }
    return ranks::sum_over_ranks(sum);
}

} // namespace shockdem::cli
