// poly.builder: the Voronoi grain builder (dem/geometry/polycrystal.hpp) on the shipped polycrystal decks at the
// CI size (810 um x 135 um; full size without --quick): parameter validation, overlaps, holes, coverage, mass,
// orientation statistics and seed reproducibility.
#include "core/error.hpp"
#include "dem/geometry/gap_filler.hpp"
#include "verification/poly/poly_models.hpp"
#include "verification/registry.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numeric>

namespace shockdem::verification {
namespace {

using verify::Basis;
using verify::Tolerance;

constexpr double kPi = 3.14159265358979323846;

// 1 if build_polycrystal rejects p with an InputError, else 0.
double rejected(const dem::PolycrystalParams& p) {
    try {
        (void)dem::build_polycrystal(p);
    } catch (const InputError&) {
        return 1.0;
    }
    return 0.0;
}

// Largest 1 - l / (r_i + r_j) over ALL pairs (minimum image in y), independent of the builder's own bond
// statistics and cell lists: the elements sorted by x, each paired with every later one less than 2 r_max further
// along x (the pairs left out are farther apart in x than r_i + r_j, which the test skips anyway), so the same
// values as a loop over all N^2 / 2 pairs at O(N sqrt N).
double largest_overlap(const dem::Configuration& c) {
    const auto& p = c.particles;
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.x[a] < p.x[b]; });
    double rmax = 0.0;
    for (const double r : p.radius) rmax = std::max(rmax, r);
    double worst = -1.0;
    for (std::size_t a = 0; a < order.size(); ++a) {
        const std::size_t i = order[a];
        for (std::size_t b = a + 1; b < order.size() && p.x[order[b]] - p.x[i] <= 2.0 * rmax; ++b) {
            const std::size_t j = order[b];
            const double dx = p.x[j] - p.x[i], dy = c.box.min_image_dy(p.y[j] - p.y[i]);
            const double rs = p.radius[i] + p.radius[j];
            if (std::abs(dx) > rs || std::abs(dy) > rs) continue;
            worst = std::max(worst, 1.0 - std::hypot(dx, dy) / rs);
        }
    }
    return worst;
}

std::size_t differences(const dem::PolycrystalModel& a, const dem::PolycrystalModel& b) {
    const auto& p = a.config.particles;
    const auto& q = b.config.particles;
    if (p.size() != q.size() || a.config.bonds.size() != b.config.bonds.size()) return std::max<std::size_t>(1, p.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        n += (p.x[i] != q.x[i]) + (p.y[i] != q.y[i]) + (p.radius[i] != q.radius[i]) + (p.mass[i] != q.mass[i]) +
             (p.grain[i] != q.grain[i]) + (a.boundary[i] != b.boundary[i]);
    for (std::size_t k = 0; k < a.config.bonds.size(); ++k)
        n += (a.config.bonds.i[k] != b.config.bonds.i[k]) + (a.config.bonds.j[k] != b.config.bonds.j[k]);
    return n;
}

void run(verify::CaseContext& ctx) {
    const bool quick = ctx.quick();
    // Bad parameters are refused (InputError: one line, exit 2 from the CLI).
    const dem::PolycrystalParams base = poly::builder_params("poly_coarse", true);
    struct Bad { const char* id; const char* what; dem::PolycrystalParams p; };
    std::vector<Bad> bad;
    {
        auto p = base; p.grains = 0; bad.push_back({"reject_no_grains", "no grains (count 0)", p});
        p = base; p.grains = static_cast<std::size_t>(base.length * base.width / std::pow(1.9 * base.diameter, 2)) + 1;
        bad.push_back({"reject_small_grains", "mean grain size below 2 d", p});
        p = base; p.filler_ratio = 0.0; bad.push_back({"reject_filler_0", "filler ratio 0", p});
        p = base; p.filler_ratio = 1.0; bad.push_back({"reject_filler_1", "filler ratio 1", p});
    }
    for (const auto& b : bad)
        ctx.check(Basis::Consistency, b.id, fmt::format("builder refuses: {}", b.what), rejected(b.p), 1.0,
                  Tolerance::absolute(0.0), "", "InputError (the CLI's exit 2 with one line; tests/cli)");

    for (const std::string name : {"poly_coarse", "poly_fine"}) {
        const dem::PolycrystalParams q = poly::builder_params(name, quick);
        const dem::PolycrystalModel m = dem::build_polycrystal(q);
        const auto& c = m.config;
        const std::size_t n = c.particles.size();
        const std::string tag = name.substr(5);
        // Overlaps: every pair, brute force. A pair closer than (r_i + r_j)(1 - tol) must not exist (step 3 of
        // the builder); touching pairs within tol are bonds at that initial strain.
        ctx.check(Basis::Consistency, tag + "_overlap", fmt::format("{}: largest overlap 1 - l/(r_i + r_j), all pairs ({} elements)", tag, n),
                  std::max(0.0, largest_overlap(c)), 0.0, Tolerance::absolute(q.gap_tolerance), "",
                  "tolerance: the deck's gap_tolerance (pairs within it are bonded at that strain)");
        // Holes: on a grid twice as fine as the filler's own search, no point is farther than r_min from every
        // disc and from the x ends. The filler's grid guarantee is exact; the finer grid adds nothing above r_min.
        const double r_min = 0.5 * q.filler_ratio * q.diameter;
        std::vector<dem::Disc> discs;
        for (std::size_t i = 0; i < n; ++i) discs.push_back({c.particles.x[i], c.particles.y[i], c.particles.radius[i]});
        const double hole = dem::largest_clearance(discs, q.length, q.width, 0.25 * r_min, 0.5 * q.diameter);
        ctx.check(Basis::Consistency, tag + "_holes", fmt::format("{}: largest hole left / smallest filler radius", tag),
                  hole / r_min, 0.0, Tolerance::absolute(1.0), "",
                  "< 1: no hole admits a filler of the deck's filler_ratio (grid r_min/4)");
        // Mass: the power cells tile the rectangle, so the masses sum to rho0 L W h.
        ctx.check(Basis::Conservation, tag + "_mass", fmt::format("{}: sum of element cell areas / box area", tag),
                  m.cell_area_sum / m.box_area, 1.0, Tolerance::relative_to_reference(1e-9), "",
                  "total mass = rho0 x L x W x h (round-off of ~N polygon areas)");
        // Coverage against the perfect lattice pi/(2 sqrt3): the grains' interiors are perfect lattices; a
        // boundary layer holding a share f of the elements, packed no looser than 0.75 (below 2D random loose
        // packing, ~0.77), costs at most f x (0.907 - 0.75).
        std::size_t gb = 0, fillers = m.fillers;
        for (auto f : m.boundary) gb += f;
        const double share = static_cast<double>(gb) / static_cast<double>(n);
        ctx.check(Basis::Analytic, tag + "_coverage",
                  fmt::format("{}: coverage (disc area / box area); {} elements, {} fillers, {:.1f} % grain-boundary", tag,
                              n, fillers, 100.0 * share),
                  m.disc_area / m.box_area, kPi / (2.0 * std::sqrt(3.0)),
                  Tolerance::absolute(share * (kPi / (2.0 * std::sqrt(3.0)) - 0.75)), "",
                  "perfect triangular lattice pi/(2 sqrt3); tolerance: GB share x (0.907 - 0.75), see case source");
        // Seed reproducibility.
        const dem::PolycrystalModel again = dem::build_polycrystal(q);
        ctx.check(Basis::Consistency, tag + "_reproducible", fmt::format("{}: values differing between two builds with one seed", tag),
                  static_cast<double>(differences(m, again)), 0.0, Tolerance::absolute(0.0), "",
                  "positions, radii, masses, grains, flags, bonds: bit for bit");
    }

    // Orientations: 5 seeds x the fine deck's 384 grains, 6 bins over [0, 60): chi-square against uniform; 20.5 is
    // the 99.9 % point of chi-square with 5 degrees of freedom (a correct generator fails 1 run in 1000).
    const dem::PolycrystalParams f = poly::builder_params("poly_fine", false);
    std::vector<double> counts(6, 0.0);
    double total = 0.0;
    for (std::uint64_t s = 0; s < 5; ++s) {
        const auto g = dem::random_voronoi_grains(f.length, f.width, f.grains, f.seed + s);
        for (double a : g.angle_deg) {
            counts[std::min<std::size_t>(5, static_cast<std::size_t>(a / 10.0))] += 1.0;
            total += 1.0;
        }
    }
    double chi2 = 0.0;
    for (double k : counts) chi2 += (k - total / 6.0) * (k - total / 6.0) / (total / 6.0);
    ctx.check(Basis::Analytic, "orientation_uniform",
              fmt::format("grain angles: chi-square vs uniform over [0, 60), 6 bins, {} grains", static_cast<int>(total)),
              chi2, 0.0, Tolerance::absolute(20.5), "", "99.9 % point of chi-square(5)");
    verify::Figure fig;
    fig.id = "poly_orientation_histogram";
    fig.title = "Grain orientations (5 seeds x 384 grains)";
    fig.xlabel = "angle (deg)";
    fig.ylabel = "grains per 10 deg";
    verify::Series s{"histogram", {}, {}, "markers"};
    for (int k = 0; k < 6; ++k) {
        s.x.push_back(10.0 * k + 5.0);
        s.y.push_back(counts[k]);
    }
    fig.series.push_back(s);
    fig.series.push_back({"uniform", {0.0, 60.0}, {total / 6.0, total / 6.0}, "line"});
    ctx.figure(fig);
}

} // namespace

void add_poly_builder_cases(std::vector<verify::Case>& out) {
    out.push_back({"poly.builder", "polycrystal builder: validation, overlaps, holes, mass, coverage, orientations, reproducibility",
                   [](verify::CaseContext& c) { run(c); }, verify::Cost{.quick_s = 0.15, .full_s = 2.0}});
}

} // namespace shockdem::verification
