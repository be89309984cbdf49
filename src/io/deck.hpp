#pragma once
// Simulation decks (cases/*.toml; format in docs/deck.md) read into plain parameter structs, SI units.
//
// Every key is read through io::TomlTable and checked: unknown keys, quantities without or with the wrong
// unit, and non-physical values (negative lengths, a Courant number beyond the Verlet stability limit, ...)
// are InputErrors naming file:line:col and the key. `--set key=value` overrides are applied to the TOML
// before anything is read, so they are validated exactly like the file and their errors name `--set`.
// Nothing here knows about particles; src/run/ turns a Deck into a simulation.
#include "io/material_file.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace shockdem::io {

enum class SetupKind {
    FlyerPlate,  // flyer (left) moving at +impact_speed into a target at rest; periodic y, free x
    RigidWall,   // one body moving at -impact_speed into a rigid wall on its left; free on the right
    Polycrystal, // rigid_wall with a body of Voronoi grains ([grains], dem/geometry/polycrystal.hpp)
};
enum class BondLawKind {
    UniaxialTabulated,     // Option A': tabulated, uniaxial-strain Hugoniot calibrated (default)
    MurnaghanHydrostatic,  // Option A: closed-form hydrostatic Murnaghan bond
};
enum class CalibrationOrientation {
    RowsAlongY,  // close-packed rows along y, bonds at +-30 and 90 deg to x (the study's flyer plate)
    BondAlongX,  // one bond family along x
};
enum class LeftBoundary { Free, Wall, Piston };
enum class WallKind { Reflecting, Mirror };  // mirror: stiff one-sided bond with the mirror image

struct MaterialDeck {
    std::filesystem::path file;  // resolved relative to the deck's directory
    std::string phase = "alpha"; // the phase the bodies start in (a phase name of the material file)
    bool transition = false;     // the alpha -> epsilon transition coupled to the mechanics ([transition] table)
    MaterialFile data;           // the loaded material file
    const thermo::Phase& initial_phase() const { return *data.material.phase_named(phase); }
};

// [transition]: only with material.transition = true. Defaults from the material file.
struct TransitionDeck {
    std::optional<thermo::KineticsOrder> order;           // kinetics_order; default: the material file's
    std::optional<double> tau_s;                          // tau = "<time>"; empty: "d_over_vm" (tau = d / v_m)
    double rtol = 1.0e-6;                                 // CVODE relative tolerance (absolute ones tied to it)
    bool exact_branch_steps = true;                       // branch_steps = "exact" | "cvode" (KineticsSettings)
    std::optional<double> thermal_conductivity_W_mK;      // override of the material file's kappa
    // kinetics_model = "relaxation" | "greeff": overrides the material file's (applied to material.data.material)
    std::optional<thermo::KineticsLaw> kinetics_law;
};

struct GeometryDeck {
    SetupKind setup = SetupKind::FlyerPlate;
    double element_diameter_m = 0.0;
    double thickness_m = 0.0;        // h of the plane-strain discs; default: element_diameter
    double lattice_angle_deg = 30.0; // direction of one bond family from +x; 30: close-packed rows along y (study)
    double width_m = 0.0;            // periodic extent along y
    double flyer_length_m = 0.0;     // flyer_plate only
    double target_length_m = 0.0;    // flyer_plate only
    bool bonded_interface = false;   // flyer_plate only: interface = "bonded" (welded) or "contact" (the study's)
    double body_length_m = 0.0;      // rigid_wall only
    double impact_speed_m_s = 0.0;   // flyer speed (flyer_plate) or body speed toward the wall (rigid_wall)
};

// [grains]: only with setup = "polycrystal".
struct GrainsDeck {
    std::size_t count = 0;            // number of grains (count, or from mean_size = sqrt(area / count))
    std::uint64_t seed = 1;           // seed of the grain generator (same seed, same model bit for bit)
    double filler_ratio = 0.5;        // smallest boundary filler diameter / d
    double gap_tolerance = 0.01;      // |l / (r_i + r_j) - 1| below which two elements touch (bond)
    double angle_deg = -1.0;          // >= 0: every grain at this lattice angle (single-crystal checks); < 0: random
    long long wall_layer_columns = 3; // columns of flyer-orientation lattice against the wall (0: none)
};

struct BondLawDeck {
    BondLawKind model = BondLawKind::UniaxialTabulated;
    CalibrationOrientation calibration = CalibrationOrientation::RowsAlongY;
    double damping_ratio = 0.0;             // c_n as a fraction of the pair's critical damping
    std::optional<double> break_strain;     // tensile bond strain at which a bond becomes a contact; absent: off
    // Plastic relaxation of the lattice stress through per-bond rest lengths (dem/plastic_relaxation.hpp)
    bool plastic_relaxation = false;
    double flow_stress_Pa = 0.0;            // Y: flow where the max shear stress exceeds Y/2
    double relaxation_time_s = 1e-9;        // t_r
    bool relax_mean_to_eos = true;          // relax sigma - p(J) I (true) or the deviator alone
};

struct BoundaryDeck {
    LeftBoundary left = LeftBoundary::Free;
    WallKind wall = WallKind::Reflecting;
    double piston_speed_m_s = 0.0;  // left = piston: prescribed x velocity of the leftmost column
};

struct RunDeck {
    double end_time_s = 0.0;
    double courant = 0.1;             // dt = courant * d / c_L (Verlet limit of the linear lattice: 0.866)
    double snapshot_interval_s = 0.0; // particle snapshot + profile cadence
    long long timeseries_every_steps = 50;
    long long surface_every_steps = 5;     // surface_velocity.csv cadence (rear free face, issue 19)
    long long checkpoint_every_steps = 0;  // 0: only at the end
    double profile_bin_m = 0.0;       // default: 3 element diameters
    long long progress_every_s = 2;   // seconds between progress lines (runs longer than that)
    bool load_balance = true;         // a run decomposed over MPI ranks balances at its snapshots (run/load_balance.hpp)
};

struct Deck {
    std::string file;                 // as given (for messages)
    std::string text;                 // the deck file's text (stored in output and checkpoints)
    std::vector<std::string> overrides;  // the --set arguments, in order
    std::string title;
    MaterialDeck material;
    TransitionDeck transition;
    GeometryDeck geometry;
    GrainsDeck grains;
    BondLawDeck bond_law;
    BoundaryDeck boundary;
    RunDeck run;
    // "file:line:col: key 'a.b'" (or the --set argument) of keys that checks after loading name; where() falls
    // back to "file: key 'a.b'" for a key the file does not have (a default).
    std::map<std::string, std::string> locations;
    std::string where(const std::string& dotted) const;
    // The normalised deck ("a.b.key = <TOML value>", sorted; the material file's lines as "material.file:<key> =
    // ..."), without the keys a restart may change (kRestartMayChange): a checkpoint stores it and its hash, and
    // a restart under another deck names the first differing key.
    std::vector<std::string> fingerprint_lines;
    // Not from the file: a mechanics-only run of a Mie-Grueneisen material (the cold lattice, no element model, no
    // temperatures), which `run` refuses; `bench coupled` sets it for its transition-off baseline.
    bool cold_mechanics_baseline = false;
};

// Keys a restart may change (run length and output cadence; not the physics).
extern const std::set<std::string> kRestartMayChange;

// Verlet stability limit of the linear triangular lattice as a Courant number c_L dt / d:
// dt_crit = 2/omega_max, omega_max = sqrt(6 k/m), c_L = (3/(2 sqrt 2)) d sqrt(k/m) -> 3/sqrt(12).
inline constexpr double kCourantVerletLimit = 0.8660254037844386;
// Largest impact (or piston) speed a deck accepts [m/s] (deck.cpp says why).
inline constexpr double kMaxImpactSpeed_m_s = 10000.0;

// `overrides`: "dotted.key=value" strings from --set.
Deck load_deck(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});
Deck load_deck_string(std::string_view text, const std::string& display_name, const std::filesystem::path& base_dir,
                      const std::vector<std::string>& overrides = {});

std::string_view setup_name(SetupKind k);
std::string_view bond_law_name(BondLawKind k);

} // namespace shockdem::io
