// shockdem bench mechanics: throughput of the DEM stepper on the flyer-plate workload, in particle-steps per
// second. The geometry mirrors the LAMMPS reference deck (../shared/bench/lammps/in.flyer): two plates of a
// triangular lattice with a bond along x (angle 0), nx sites per row and 2 ny rows each (N = 4 nx ny),
// periodic in y, free in x, the flyer moving into the target; d = 9 um alpha iron, Option A' (the default law),
// damping off, the default Courant number. Only the stepping loop is timed (LAMMPS's "Loop time").
#include "cli/commands.hpp"
#include "cli/common_options.hpp"
#include "core/error.hpp"
#include "dem/simulation.hpp"
#include "dem/simd_kernels.hpp"
#include "dem/threads.hpp"
#include "io/deck.hpp"
#include "cli/bench_simulation.hpp"
#include "ranks/ranks.hpp"
#include "run/build_simulation.hpp"
#include "run/memory_estimate.hpp"
#include "io/table.hpp"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <fmt/format.h>
#include <iostream>

namespace shockdem::cli {
namespace {

constexpr double sqrt3 = 1.7320508075688772;

struct BenchMechanicsArgs {
    MaterialOption material;
    FormatOption format;
    long n = 25200;
    long steps = 0;  // 0: about 2e8 particle-steps
    double speed_m_s = 500.0;
    double damping = 0.0;
    std::string law = "uniaxial_tabulated";
    std::string kernel = "auto";  // auto: the SIMD bond pass where the CPU has it; scalar: the portable pass
    std::string deck;             // a deck's configuration and mechanics instead of the bench's plates
    std::vector<std::string> sets;
    bool memory = false;          // --memory: the heap bytes per element by structure
    ThreadsOption threads;
};

// The reference deck's sizes (nx, ny) for its four particle counts; other N get ny ~ sqrt(N / 20.6) (the
// 25k aspect ratio), at least 2.
void lattice_size(long n, long& nx, long& ny) {
    struct P { long n, nx, ny; };
    for (const P& p : {P{5000, 625, 2}, P{25200, 180, 35}, P{250000, 500, 125}, P{1000000, 1000, 250}})
        if (std::abs(static_cast<double>(n - p.n)) <= 0.02 * static_cast<double>(p.n)) {
            nx = p.nx;
            ny = p.ny;
            return;
        }
    ny = std::max(2L, std::lround(std::sqrt(static_cast<double>(n) / 20.6)));
    nx = std::max(2L, std::lround(static_cast<double>(n) / (4.0 * static_cast<double>(ny))));
}

// The workload: the bench's own flyer plates, or a deck's configuration and mechanics (its element model left out).
struct Workload {
    dem::Configuration config;
    dem::BondLawMaterial material;
    dem::SimulationParams params;
    long nx = 0, ny = 0;
    std::string what;
};

Workload workload(const BenchMechanicsArgs& a) {
    Workload w;
    if (!a.deck.empty()) {
        auto sets = a.sets;
        sets.push_back(fmt::format("geometry.impact_speed={} m/s", a.speed_m_s));
        io::Deck d = io::load_deck(a.deck, sets);
        d.material.transition = false;
        d.cold_mechanics_baseline = true;  // a Mie-Grueneisen deck's cold lattice (bench coupled's baseline)
        w.config = run::build_configuration(d).config;
        w.material = run::bond_law_material(d);
        w.params = run::simulation_params(d);
        w.what = fmt::format("{} at {} m/s (its mechanics, no element model)", a.deck, a.speed_m_s);
        return w;
    }
    const auto mf = a.material.load();
    const auto& m = mf.material;
    lattice_size(a.n, w.nx, w.ny);
    const double d = 9e-6;
    dem::FlyerPlateParams fp;
    fp.density = m.parent.data().rho0_kg_m3;
    fp.diameter = d;
    fp.angle_deg = 0.0;
    fp.width = static_cast<double>(w.ny) * sqrt3 * d;
    fp.flyer_length = static_cast<double>(w.nx) * d;
    fp.target_length = fp.flyer_length;
    fp.impact_speed = a.speed_m_s;
    w.config = dem::build_flyer_plate(fp);
    w.material = {m.parent.cold(), m.product.cold()};
    w.params.bond_law.kind = dem::parse_bond_law_kind(a.law, "--law");
    w.params.damping_fraction = a.damping;
    w.what = fmt::format("flyer impact at {} m/s, law {}", a.speed_m_s, a.law);
    return w;
}

void run(const BenchMechanicsArgs& a) {
    if (a.n < 100 || a.n > 50'000'000) throw InputError(fmt::format("--n: {} must lie in [100, 5e7]", a.n));
    if (a.steps < 0) throw InputError("--steps: must be >= 0");
    run::check_memory(run::estimate_bench_memory(static_cast<double>(a.n)), 1.0, "--n");
    if (!(a.speed_m_s > 0) || !std::isfinite(a.speed_m_s)) throw InputError("--speed: must be a positive number of m/s");
    // the deck's range for run.damping_ratio (io/deck.cpp)
    if (!(a.damping >= 0.0 && a.damping <= 1.0))
        throw InputError(fmt::format("--damping: {} must be in [0, 1] (a fraction of critical damping)", a.damping));
    if (a.kernel != "auto" && a.kernel != "scalar")
        throw InputError(fmt::format("--kernel: '{}' is not auto or scalar", a.kernel));
    dem::detail::set_simd_enabled(a.kernel == "auto");
    const auto t_setup = std::chrono::steady_clock::now();
    Workload w = workload(a);
    const long N = static_cast<long>(w.config.particles.size());
    // On several MPI ranks: one simulation decomposed in slabs along x (ranks/slab_domain.hpp), each rank stepping its
    // own elements; one rank: the undecomposed simulation.
    BenchSimulation b = make_bench_simulation(std::move(w.config), w.material, w.params);
    const auto& sim = b.sim;
    const auto& domain = b.domain;
    const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
    const long steps = a.steps > 0 ? a.steps : std::max(50L, static_cast<long>(2e8 / static_cast<double>(N)));
    const auto e0 = sim->totals().energy();
    const auto t0 = std::chrono::steady_clock::now();
    sim->advance(steps);
    double loop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    loop_s = b.slowest(loop_s);
    const auto tot = sim->totals();
    const std::uint64_t digest = state_digest(b, false);
    const double rate = static_cast<double>(N) * static_cast<double>(steps) / loop_s;
    // The simulation's heap (capacities, by structure; summed over ranks) and the process's peak resident set (the
    // build included; the largest rank's).
    auto parts = sim->memory_use();
    std::vector<double> bytes;
    for (const auto& q : parts) bytes.push_back(static_cast<double>(q.bytes));
    rusage ru{};
    getrusage(RUSAGE_SELF, &ru);
    double peak_MiB = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
    const double ghosts = b.ghosts_max();
    if (domain) {
        domain->sum_over_processes(bytes);
        peak_MiB = domain->max_over_processes(peak_MiB);
    }
    double heap = 0.0;
    for (const double b : bytes) heap += b;
    if (ranks::rank() != 0) return;
    io::Table t({"N", "nx", "ny", "steps", "threads", "setup_s", "loop_s", "particle_steps_per_s", "ns_per_particle_step",
                 "contact_builds", "rel_energy_error", "kernel", "bytes_per_element", "peak_rss_MiB", "ranks",
                 "ghosts_per_rank_max", "state_digest"});
    t.add_row({std::to_string(N), std::to_string(w.nx), std::to_string(w.ny), std::to_string(steps),
               std::to_string(dem::threads()), io::format_number(setup_s, 4), io::format_number(loop_s, 5),
               io::format_number(rate, 5), io::format_number(1e9 / rate, 4), std::to_string(sim->contacts().builds),
               io::format_number((tot.energy() - e0) / e0, 3), dem::detail::simd_kernel_name(),
               io::format_number(heap / static_cast<double>(N), 4), io::format_number(peak_MiB, 4),
               std::to_string(ranks::size()), io::format_number(ghosts, 6), fmt::format("{:016x}", digest)});
    a.format.notes_stream() << fmt::format("# {}, {} elements, dt = {:.4g} s (Courant {}){}\n", w.what, N, sim->dt(),
                                           w.params.courant,
                                           domain ? fmt::format(", decomposed over {} ranks (slabs along x)", ranks::size())
                                                  : std::string());
    t.print(std::cout, a.format.format());
    if (a.memory) {
        io::Table m({"structure", "MiB", "bytes_per_element"});
        for (std::size_t k = 0; k < parts.size(); ++k)
            m.add_row({parts[k].name, io::format_number(bytes[k] / 1048576.0, 4),
                       io::format_number(bytes[k] / static_cast<double>(N), 4)});
        m.add_row({"total", io::format_number(heap / 1048576.0, 4), io::format_number(heap / static_cast<double>(N), 4)});
        // After the row: on stdout for people; with --format csv on stderr (notes), so stdout stays one table.
        std::ostream& mo = a.format.format() == io::TableFormat::Csv ? a.format.notes_stream() : std::cout;
        mo << '\n';
        m.print(mo, a.format.format());
    }
}

} // namespace

void add_bench_mechanics_command(CLI::App& app, CliState& /*state*/) {
    auto args = std::make_shared<BenchMechanicsArgs>();
    auto* c = bench_command(app).add_subcommand(
        "mechanics", "DEM stepper throughput on the flyer-plate workload (particle-steps per second; --threads).\n"
                     "Under mpirun on several ranks (the MPI build): one simulation decomposed in slabs along x.\n"
                     "Columns: N,nx,ny,steps,threads,setup_s,loop_s,particle_steps_per_s,ns_per_particle_step,contact_builds,"
                     "rel_energy_error,kernel,bytes_per_element,peak_rss_MiB,ranks,ghosts_per_rank_max,state_digest "
                     "(a hash of every element's final state bits; --memory: the heap by structure)");
    add_max_memory_option(*c);
    c->add_option("--n", args->n, "number of particles (5000, 25200, 250000, 1000000 match the LAMMPS deck)")
        ->check(integer_in(100, 50'000'000));
    c->add_option("--steps", args->steps, "steps to time (default: about 2e8 particle-steps)")
        ->check(integer_in(0, 1'000'000'000));
    c->add_option("--speed", args->speed_m_s, "flyer speed [m/s]")->check(number_in(0.0, 1e4, "m/s"));
    c->add_option("--damping", args->damping, "central damping as a fraction of critical (default 0)")->check(number_in(0.0, 1.0, ""));
    c->add_option("--kernel", args->kernel, "bond pass: auto (AVX-512 where the CPU has it) or scalar; same results");
    c->add_option("--law", args->law, "bond law: uniaxial_tabulated (default) or murnaghan_hydrostatic");
    c->add_option("--deck", args->deck, "a deck's configuration and mechanics (its element model left out) instead of "
                                        "the bench's flyer plates; --speed sets its impact speed, --set its keys");
    c->add_option("--set", args->sets, "override a deck key (repeatable; with --deck)")->allow_extra_args(false);
    c->add_flag("--memory", args->memory, "also print the simulation's heap bytes per element by structure (with "
                                          "--format csv on stderr, so stdout stays one table)");
    finish_bench_command(*c, args, &run);
}

} // namespace shockdem::cli
