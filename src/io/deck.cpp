#include "io/deck.hpp"

#include "core/error.hpp"
#include "io/input_ranges.hpp"
#include "io/toml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>

namespace shockdem::io {
namespace {

using units::Dimension;

// Physical ranges of the deck's lengths and times (docs/deck.md). DEM elements are mesoscale: below 1 nm they
// would be atoms, and a length over 10 m or an element count over kMaxElements is a typing error or an
// overflow (1e300 um converts to a size_t that wraps and silently drops a body).
constexpr Range kDiameter{1.0e-9, 0.1, Bound::Closed, Bound::Closed, 1.0e-6, "um"};
constexpr Range kThickness{1.0e-9, 1.0, Bound::Closed, Bound::Closed, 1.0e-6, "um"};
constexpr Range kExtent{0.0, 10.0, Bound::Open, Bound::Closed, 1.0e-6, "um"};
constexpr Range kEndTime{0.0, 1.0, Bound::Open, Bound::Closed, 1.0e-6, "us"};
constexpr double kMaxElements = 1.0e9;   // the bond and contact lists index elements with uint32 (2^31 / 2 pairs)
constexpr double kMaxSnapshots = 1.0e6;  // each snapshot is a file and a profile kept in memory
constexpr long long kMaxStepCount = 1000000000000LL;  // cadences in steps: 1e12 (no overflow in step arithmetic)

// One of a fixed set of spellings; the message lists them.
template <class E>
E choice(const TomlTable& t, std::string_view key, const std::vector<std::pair<std::string, E>>& options, E fallback) {
    const auto s = t.optional_string(key);
    if (!s) return fallback;
    std::string names;
    for (const auto& [name, value] : options) {
        if (name == *s) return value;
        names += (names.empty() ? "" : ", ") + name;
    }
    throw InputError(fmt::format("{}: unknown value '{}' (one of: {})", t.where(key), *s, names));
}

double positive(const TomlTable& t, std::string_view key, double v, std::string_view what) {
    if (!(v > 0.0) || !std::isfinite(v))
        throw InputError(fmt::format("{}: {} must be positive and finite, got {}", t.where(key), what, v));
    return v;
}

double non_negative(const TomlTable& t, std::string_view key, double v, std::string_view what) {
    if (!(v >= 0.0) || !std::isfinite(v))
        throw InputError(fmt::format("{}: {} must be zero or positive, got {}", t.where(key), what, v));
    return v;
}

double required_positive(const TomlTable& t, std::string_view key, Dimension d, std::string_view what) {
    return positive(t, key, t.quantity(key, d), what);
}

std::optional<double> optional_positive(const TomlTable& t, std::string_view key, Dimension d, std::string_view what) {
    if (auto v = t.optional_quantity(key, d)) return positive(t, key, *v, what);
    return std::nullopt;
}

void read_material(const TomlTable& root, const std::filesystem::path& base_dir, MaterialDeck& m) {
    const auto t = root.require_table("material");
    const std::string file = t.string("file");
    std::filesystem::path p(file);
    if (p.is_relative()) p = base_dir / p;
    if (!std::filesystem::exists(p))
        throw InputError(fmt::format("{}: material file '{}' not found (looked for {}; relative paths are relative "
                                     "to the deck's directory)",
                                     t.where("file"), file, p.string()));
    m.file = p.lexically_normal();
    m.data = load_material_file(m.file);
    if (auto ph = t.optional_string("phase")) m.phase = *ph;
    if (!m.data.material.phase_named(m.phase))
        throw InputError(fmt::format("{}: unknown phase '{}' (the material file {} has '{}' and '{}')", t.where("phase"),
                                     m.phase, m.file.string(), m.data.material.parent.data().name,
                                     m.data.material.product.data().name));
    m.transition = t.optional_boolean("transition").value_or(false);
    if (m.transition && m.phase != m.data.material.parent.data().name)
        throw InputError(fmt::format("{}: with transition = true the bodies start in the parent phase '{}' (lambda = 0); "
                                     "got phase = '{}'",
                                     t.where("phase"), m.data.material.parent.data().name, m.phase));
}

void read_transition(const TomlTable& root, const MaterialDeck& m, TransitionDeck& tr) {
    const auto t = root.table("transition");
    if (!t) return;
    if (!m.transition)
        throw InputError(fmt::format("{}: the [transition] table applies to material.transition = true only",
                                     t->where(t->keys().empty() ? std::string() : t->keys().front())));
    if (auto k = t->optional_integer("kinetics_order")) {
        if (*k != 1 && *k != 2)
            throw InputError(fmt::format("{}: must be 1 (first order) or 2 (second order), got {}",
                                         t->where("kinetics_order"), *k));
        tr.order = *k == 1 ? thermo::KineticsOrder::First : thermo::KineticsOrder::Second;
    }
    if (t->has("tau")) {
        const auto s = t->optional_string("tau");
        if (s && *s == "d_over_vm") {
            tr.tau_s.reset();
        } else {
            const double tau = t->quantity("tau", Dimension::Time);
            if (!(tau > 0.0) || !std::isfinite(tau) || tau > 1.0)
                throw InputError(fmt::format("{}: relaxation time must be positive and at most 1 s (or \"d_over_vm\" "
                                             "for tau = d / v_m), got {} s",
                                             t->where("tau"), tau));
            tr.tau_s = tau;
        }
    }
    if (auto r = t->optional_quantity("rtol", Dimension::Dimensionless)) {
        if (!std::isfinite(*r) || *r < 1e-12 || *r > 1e-2)
            throw InputError(fmt::format("{}: CVODE relative tolerance must be in [1e-12, 1e-2], got {}", t->where("rtol"), *r));
        tr.rtol = *r;
    }
    if (t->has("branch_steps")) {
        const auto v = t->string("branch_steps");
        if (v != "exact" && v != "cvode")
            throw InputError(fmt::format("{}: must be \"exact\" (steps on one branch in closed form, CVODE at switches) "
                                         "or \"cvode\" (CVODE on every step of a transforming element), got \"{}\"",
                                         t->where("branch_steps"), v));
        tr.exact_branch_steps = v == "exact";
    }
    if (auto model = t->optional_string("kinetics_model")) {
        if (*model != "relaxation" && *model != "greeff")
            throw InputError(fmt::format("{}: must be \"relaxation\" (the study's Eq. 11) or \"greeff\" (Greeff's rate "
                                         "law, the material file's [transition.greeff]), got \"{}\"",
                                         t->where("kinetics_model"), *model));
        if (*model == "greeff" && !m.data.material.greeff.given())
            throw InputError(fmt::format("{}: \"greeff\" needs the material file's [transition.greeff] table "
                                         "(rate_W_per_s, energy_B); {} has none",
                                         t->where("kinetics_model"), m.file.string()));
        tr.kinetics_law = *model == "greeff" ? thermo::KineticsLaw::Greeff : thermo::KineticsLaw::Relaxation;
        const auto order = tr.order.value_or(m.data.material.kinetics_order);
        if (tr.kinetics_law == thermo::KineticsLaw::Greeff && order != thermo::KineticsOrder::First)
            throw InputError(fmt::format("{}: \"greeff\" is first order in the remaining phase; kinetics_order must be 1",
                                         t->where("kinetics_model")));
    }
    if (auto k = t->optional_quantity("thermal_conductivity", Dimension::ThermalConductivity)) {
        if (!std::isfinite(*k) || *k < 0.0 || *k >= 1e5)
            throw InputError(fmt::format("{}: thermal conductivity must be in [0, 1e5) W/(m*K) (0 = no conduction), got {}",
                                         t->where("thermal_conductivity"), *k));
        tr.thermal_conductivity_W_mK = *k;
    }
}

void read_geometry(const TomlTable& root, GeometryDeck& g) {
    const auto t = root.require_table("geometry");
    (void)t.string("setup");  // required: missing -> "missing key 'geometry.setup'"
    g.setup = choice<SetupKind>(t, "setup", {{"flyer_plate", SetupKind::FlyerPlate}, {"rigid_wall", SetupKind::RigidWall},
                                                      {"polycrystal", SetupKind::Polycrystal}},
                                SetupKind::FlyerPlate);
    g.element_diameter_m = in_range(t, "element_diameter", required_positive(t, "element_diameter", Dimension::Length,
                                                                             "element diameter"),
                                    kDiameter, "element diameter");
    g.thickness_m = in_range(t, "thickness",
                             optional_positive(t, "thickness", Dimension::Length, "thickness h").value_or(g.element_diameter_m),
                             kThickness, "thickness h");
    if (auto a = t.optional_quantity("lattice_angle_deg", Dimension::Dimensionless)) {
        if (!std::isfinite(*a) || *a < 0.0 || *a >= 60.0)
            throw InputError(fmt::format("{}: lattice angle must be in [0, 60) degrees (the triangular lattice repeats "
                                         "every 60), got {}",
                                         t.where("lattice_angle_deg"), *a));
        g.lattice_angle_deg = *a;
    }
    g.width_m = in_range(t, "width", required_positive(t, "width", Dimension::Length, "width (periodic in y)"), kExtent,
                         "width");
    if (g.width_m < g.element_diameter_m)
        throw InputError(fmt::format("{}: width {} um is less than one element diameter ({} um)", t.where("width"),
                                     g.width_m * 1e6, g.element_diameter_m * 1e6));
    const double speed = t.quantity("impact_speed", Dimension::Velocity);
    g.impact_speed_m_s = non_negative(t, "impact_speed", speed, "impact speed");
    // The model's domain: the experimental Hugoniot reaches up = 3 km/s (a 6 km/s symmetric impact); well before
    // 10 km/s the compression leaves the bond tables (s >= 0.55) and the explicit step's stability (seen: a
    // transition run at 5 km/s ends in a CVODE failure at 5 TPa). Larger values are typing errors or overflow.
    if (g.impact_speed_m_s > kMaxImpactSpeed_m_s)
        throw InputError(fmt::format("{}: impact speed {} m/s is beyond the model's range (at most {} km/s)",
                                     t.where("impact_speed"), g.impact_speed_m_s, kMaxImpactSpeed_m_s * 1e-3));
    if (g.setup == SetupKind::FlyerPlate) {
        g.flyer_length_m = in_range(t, "flyer_length", required_positive(t, "flyer_length", Dimension::Length, "flyer length"),
                                    kExtent, "flyer length");
        g.target_length_m = in_range(t, "target_length",
                                     required_positive(t, "target_length", Dimension::Length, "target length"), kExtent,
                                     "target length");
        for (auto [key, len] : {std::pair{"flyer_length", g.flyer_length_m}, std::pair{"target_length", g.target_length_m}})
            if (len < 2.0 * g.element_diameter_m)
                throw InputError(fmt::format("{}: {} um is shorter than two element diameters", t.where(key), len * 1e6));
        // The flyer-target interface: "contact" (the study's: compression-only contacts) or "bonded" (welded from the
        // start: the interface pairs are bonds; docs/mechanics.md "Bonded interface").
        g.bonded_interface = choice<bool>(t, "interface", {{"contact", false}, {"bonded", true}}, false);
    } else {
        if (t.has("interface"))
            throw InputError(fmt::format("{}: 'interface' applies to setup = \"flyer_plate\" only", t.where("interface")));
        g.body_length_m = in_range(t, "body_length", required_positive(t, "body_length", Dimension::Length, "body length"),
                                   kExtent, "body length");
        if (g.body_length_m < 2.0 * g.element_diameter_m)
            throw InputError(fmt::format("{}: {} um is shorter than two element diameters", t.where("body_length"),
                                         g.body_length_m * 1e6));
    }
}

// Mirrors dem::build_polycrystal's checks with file:line:key (the builder's own messages cover programmatic use).
void read_grains(const TomlTable& root, const GeometryDeck& g, GrainsDeck& gr) {
    const auto t = root.table("grains");
    if (g.setup != SetupKind::Polycrystal) {
        if (t) throw InputError(fmt::format("{}: the [grains] table applies to geometry.setup = \"polycrystal\" only",
                                            t->where(t->keys().empty() ? std::string() : t->keys().front())));
        return;
    }
    if (!t) throw InputError(fmt::format("{}: setup \"polycrystal\" needs a [grains] table (count or mean_size)", root.where("geometry")));
    const double area = g.body_length_m * g.width_m, d = g.element_diameter_m;
    if (t->has("count") == t->has("mean_size"))
        throw InputError(fmt::format("{}: give exactly one of 'count' and 'mean_size'",
                                     t->where(t->has("count") ? "count" : "mean_size")));
    if (t->has("count")) {
        const long long n = t->integer("count");
        if (n < 1) throw InputError(fmt::format("{}: number of grains must be at least 1, got {}", t->where("count"), n));
        gr.count = static_cast<std::size_t>(n);
    } else {
        const double size = positive(*t, "mean_size", t->quantity("mean_size", Dimension::Length), "mean grain size");
        gr.count = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(area / (size * size))));
    }
    const double mean = std::sqrt(area / static_cast<double>(gr.count));
    if (gr.count > 1 && mean < 2.0 * d)
        throw InputError(fmt::format("{}: mean grain size {:.4g} um is below two element diameters ({:.4g} um)",
                                     t->where(t->has("count") ? "count" : "mean_size"), mean * 1e6, 2e6 * d));
    if (auto s = t->optional_integer("seed")) {
        if (*s < 0) throw InputError(fmt::format("{}: seed must be an integer >= 0, got {}", t->where("seed"), *s));
        gr.seed = static_cast<std::uint64_t>(*s);
    }
    // (2/sqrt3 - 1): the largest hole of a perfect lattice (dem::kMinFillerRatio).
    constexpr double kLatticeHole = 0.15470053837925153;
    if (auto f = t->optional_quantity("filler_ratio", Dimension::Dimensionless)) {
        if (!(*f > kLatticeHole && *f < 1.0))
            throw InputError(fmt::format("{}: filler diameter ratio must lie in ({:.4f}, 1) (at or below {:.4f} every "
                                         "interstice of a perfect lattice would be filled), got {}",
                                         t->where("filler_ratio"), kLatticeHole, kLatticeHole, *f));
        gr.filler_ratio = *f;
    }
    if (auto e = t->optional_quantity("gap_tolerance", Dimension::Dimensionless)) {
        if (!(*e > 0.0 && *e < 0.1))
            throw InputError(fmt::format("{}: gap tolerance must lie in (0, 0.1), got {}", t->where("gap_tolerance"), *e));
        gr.gap_tolerance = *e;
    }
    if (auto a = t->optional_quantity("angle_deg", Dimension::Dimensionless)) {
        if (!std::isfinite(*a) || *a < 0.0 || *a >= 60.0)
            throw InputError(fmt::format("{}: grain lattice angle must be in [0, 60) degrees, got {}", t->where("angle_deg"), *a));
        gr.angle_deg = *a;
    }
    if (auto c = t->optional_integer("wall_layer_columns")) {
        if (*c < 0 || *c > 1000)
            throw InputError(fmt::format("{}: wall layer columns must be an integer in [0, 1000], got {}", t->where("wall_layer_columns"), *c));
        gr.wall_layer_columns = *c;
    }
}

// The number of elements the geometry builds, from the areas (the lattice cell of diameter d is sqrt(3)/2 d^2).
double element_estimate(const GeometryDeck& g) {
    const double len = g.setup == SetupKind::FlyerPlate ? g.flyer_length_m + g.target_length_m : g.body_length_m;
    return len * g.width_m / (0.8660254037844386 * g.element_diameter_m * g.element_diameter_m);
}

void check_element_count(const TomlTable& root, const GeometryDeck& g) {
    const double n = element_estimate(g);
    if (n > kMaxElements)
        throw InputError(fmt::format("{}: the geometry builds about {:.3g} elements of d = {:g} um; at most {:g}",
                                     root.require_table("geometry").where("element_diameter"), n,
                                     g.element_diameter_m * 1e6, kMaxElements));
}

void read_bond_law(const TomlTable& root, BondLawDeck& b) {
    const auto t = root.require_table("bond_law");
    b.model = choice<BondLawKind>(t, "model",
                                  {{"uniaxial_tabulated", BondLawKind::UniaxialTabulated},
                                   {"murnaghan_hydrostatic", BondLawKind::MurnaghanHydrostatic}},
                                  BondLawKind::UniaxialTabulated);
    b.calibration = choice<CalibrationOrientation>(
        t, "calibration", {{"rows_along_y", CalibrationOrientation::RowsAlongY}, {"bond_along_x", CalibrationOrientation::BondAlongX}},
        CalibrationOrientation::RowsAlongY);
    if (b.model == BondLawKind::MurnaghanHydrostatic && t.has("calibration"))
        throw InputError(fmt::format("{}: 'calibration' applies to model = \"uniaxial_tabulated\" only", t.where("calibration")));
    const double zeta = t.quantity("damping_ratio", Dimension::Dimensionless);
    if (!std::isfinite(zeta) || zeta < 0.0 || zeta > 1.0)
        throw InputError(fmt::format("{}: damping ratio (fraction of critical damping) must be in [0, 1], got {}",
                                     t.where("damping_ratio"), zeta));
    b.damping_ratio = zeta;
    if (auto s = t.optional_quantity("break_strain", Dimension::Dimensionless)) {
        if (!std::isfinite(*s) || *s <= 0.0 || *s >= 1.0)
            throw InputError(fmt::format("{}: tensile break strain must be in (0, 1), got {}", t.where("break_strain"), *s));
        b.break_strain = *s;
    }
    b.plastic_relaxation = t.optional_boolean("plastic_relaxation").value_or(false);
    if (!b.plastic_relaxation) {
        for (const char* key : {"flow_stress", "relaxation_time", "relax_mean_to_eos"})
            if (t.has(key))
                throw InputError(fmt::format("{}: '{}' applies to plastic_relaxation = true only", t.where(key), key));
        return;
    }
    if (auto y = t.optional_quantity("flow_stress", Dimension::Pressure)) {
        if (!std::isfinite(*y) || *y < 0.0 || *y > 1.0e12)
            throw InputError(fmt::format("{}: flow stress must be in [0, 1000 GPa], got {} Pa", t.where("flow_stress"), *y));
        b.flow_stress_Pa = *y;
    }
    if (auto tr = t.optional_quantity("relaxation_time", Dimension::Time)) {
        if (!std::isfinite(*tr) || *tr <= 0.0 || *tr > 1.0)
            throw InputError(fmt::format("{}: relaxation time must be in (0, 1 s], got {} s", t.where("relaxation_time"), *tr));
        b.relaxation_time_s = *tr;
    }
    b.relax_mean_to_eos = t.optional_boolean("relax_mean_to_eos").value_or(true);
}

void read_boundary(const TomlTable& root, const GeometryDeck& g, BoundaryDeck& b) {
    const auto t = root.table("boundary");
    const bool wall_setup = g.setup == SetupKind::RigidWall || g.setup == SetupKind::Polycrystal;
    const LeftBoundary fallback = wall_setup ? LeftBoundary::Wall : LeftBoundary::Free;
    if (!t) {
        b.left = fallback;
        return;
    }
    b.left = choice<LeftBoundary>(*t, "left", {{"free", LeftBoundary::Free}, {"wall", LeftBoundary::Wall}, {"piston", LeftBoundary::Piston}},
                                  fallback);
    if (wall_setup && b.left != LeftBoundary::Wall)
        throw InputError(fmt::format("{}: setup {} needs left = \"wall\"", t->where("left"), setup_name(g.setup)));
    b.wall = choice<WallKind>(*t, "wall", {{"reflecting", WallKind::Reflecting}, {"mirror", WallKind::Mirror}}, WallKind::Reflecting);
    if (t->has("wall") && b.left != LeftBoundary::Wall)
        throw InputError(fmt::format("{}: 'wall' applies to left = \"wall\" only", t->where("wall")));
    if (b.left == LeftBoundary::Piston)
        b.piston_speed_m_s = t->quantity("piston_speed", Dimension::Velocity);
    else if (t->has("piston_speed"))
        throw InputError(fmt::format("{}: 'piston_speed' applies to left = \"piston\" only", t->where("piston_speed")));
    if (b.left == LeftBoundary::Piston && !(std::abs(b.piston_speed_m_s) <= kMaxImpactSpeed_m_s))
        throw InputError(fmt::format("{}: piston speed {} m/s is beyond the model's range (at most {} km/s)",
                                     t->where("piston_speed"), b.piston_speed_m_s, kMaxImpactSpeed_m_s * 1e-3));
}

void read_run(const TomlTable& root, const GeometryDeck& g, RunDeck& r) {
    const auto t = root.require_table("run");
    r.end_time_s = in_range(t, "end_time", required_positive(t, "end_time", Dimension::Time, "end time"), kEndTime,
                            "end time");
    if (auto c = t.optional_quantity("courant", Dimension::Dimensionless)) {
        // Below 1e-4 a run takes 1e3x the steps of the default for no accuracy gain (and 1e-300 overflows the
        // step count).
        if (!(*c >= 1.0e-4) || *c >= kCourantVerletLimit)
            throw InputError(fmt::format("{}: Courant number c_L dt/d must be in [1e-4, {:.3f}) (velocity-Verlet limit of the "
                                         "linear lattice; compression stiffens bonds, 0.1-0.3 is safe), got {}",
                                         t.where("courant"), kCourantVerletLimit, *c));
        r.courant = *c;
    }
    r.snapshot_interval_s = required_positive(t, "snapshot_interval", Dimension::Time, "snapshot interval");
    if (r.snapshot_interval_s > r.end_time_s)
        throw InputError(fmt::format("{}: snapshot interval is longer than end_time", t.where("snapshot_interval")));
    if (r.end_time_s / r.snapshot_interval_s > kMaxSnapshots)
        throw InputError(fmt::format("{}: end_time / snapshot_interval = {:.3g} snapshots; at most {:g}",
                                     t.where("snapshot_interval"), r.end_time_s / r.snapshot_interval_s, kMaxSnapshots));
    auto count = [&](std::string_view key, long long fallback, long long min) {
        const auto v = t.optional_integer(key);
        if (!v) return fallback;
        if (*v < min || *v > kMaxStepCount)
            throw InputError(fmt::format("{}: must be an integer in [{}, {}], got {}", t.where(key), min, kMaxStepCount, *v));
        return *v;
    };
    r.timeseries_every_steps = count("timeseries_every", r.timeseries_every_steps, 1);
    r.surface_every_steps = count("surface_every", r.surface_every_steps, 1);
    r.checkpoint_every_steps = count("checkpoint_every", r.checkpoint_every_steps, 0);
    r.progress_every_s = count("progress_every_seconds", r.progress_every_s, 1);
    r.load_balance = t.optional_boolean("load_balance").value_or(true);
    r.profile_bin_m = optional_positive(t, "profile_bin", Dimension::Length, "profile bin width").value_or(3.0 * g.element_diameter_m);
    // Bins narrower than a tenth of an element hold no element (and 1e-300 m overflows the bin count).
    in_range(t, "profile_bin", r.profile_bin_m,
             Range{0.1 * g.element_diameter_m, kExtent.hi, Bound::Closed, Bound::Closed, 1.0e-6, "um"},
             "profile bin width (at least d/10)");
}

std::string read_text(const std::filesystem::path& file) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw InputError(fmt::format("{}: is a directory, not a deck file (e.g. cases/flyer_plate.toml)", file.string()));
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open deck for reading", file.string()));
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

} // namespace

std::string Deck::where(const std::string& dotted) const {
    if (auto it = locations.find(dotted); it != locations.end()) return it->second;
    return fmt::format("{}: key '{}'", file, dotted);
}

const std::set<std::string> kRestartMayChange = {"title",
                                                  "run.end_time",
                                                  "run.snapshot_interval",
                                                  "run.timeseries_every",
                                                  "run.checkpoint_every",
                                                  "run.progress_every_seconds",
                                                  "run.surface_every",
                                                  "run.load_balance"};

std::string_view setup_name(SetupKind k) {
    return k == SetupKind::FlyerPlate ? "flyer_plate" : k == SetupKind::RigidWall ? "rigid_wall" : "polycrystal";
}
std::string_view bond_law_name(BondLawKind k) {
    return k == BondLawKind::UniaxialTabulated ? "uniaxial_tabulated" : "murnaghan_hydrostatic";
}

Deck load_deck_string(std::string_view text, const std::string& display_name, const std::filesystem::path& base_dir,
                      const std::vector<std::string>& overrides) {
    TomlDocument doc = TomlDocument::parse_string(text, display_name);
    Deck d;
    d.file = display_name;
    d.text = std::string(text);
    d.overrides = overrides;
    for (const auto& o : overrides) {
        const auto eq = o.find('=');
        if (eq == std::string::npos || eq == 0)
            throw InputError(fmt::format("--set '{}': expected key=value, e.g. --set run.end_time=\"0.5 us\"", o));
        doc.set_override(std::string_view(o).substr(0, eq), std::string_view(o).substr(eq + 1), fmt::format("--set {}", o));
    }
    const TomlTable root = doc.root();
    d.title = root.optional_string("title").value_or("");
    read_material(root, base_dir, d.material);
    read_transition(root, d.material, d.transition);
    if (d.transition.kinetics_law) d.material.data.material.kinetics_law = *d.transition.kinetics_law;
    read_geometry(root, d.geometry);
    read_grains(root, d.geometry, d.grains);
    check_element_count(root, d.geometry);
    read_bond_law(root, d.bond_law);
    read_boundary(root, d.geometry, d.boundary);
    read_run(root, d.geometry, d.run);
    doc.reject_unknown_keys();
    // Locations of the keys that checks after loading (runner, memory estimate, restart) name.
    for (const char* key : {"run.end_time", "run.snapshot_interval", "run.courant", "geometry.element_diameter",
                            "geometry.width", "geometry.impact_speed", "boundary.piston_speed", "geometry.flyer_length",
                            "geometry.target_length", "geometry.body_length", "geometry.lattice_angle_deg",
                            "geometry.thickness", "bond_law.model", "bond_law.relaxation_time", "bond_law.flow_stress"})
        d.locations[key] = doc.where(key);
    d.fingerprint_lines = doc.normalised_lines(kRestartMayChange);
    for (const auto& line : d.material.data.normalised) d.fingerprint_lines.push_back("material.file:" + line);
    return d;
}

Deck load_deck(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
    const std::string text = read_text(file);
    const auto base = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
    return load_deck_string(text, file.string(), base, overrides);
}

} // namespace shockdem::io
