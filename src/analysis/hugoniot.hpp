#pragma once
// Shock states from a sequence of 1D profiles of one body (waves running toward +x into it): wave speeds by a
// linear fit of each front's position over time, and the plateau state behind each wave (particle velocity
// relative to the undisturbed state, sigma_xx, V/V0 from the measured density). Also the Rankine-Hugoniot
// relations used to check them. No file formats: profiles in, numbers out.
#include "analysis/fronts.hpp"
#include "analysis/profile.hpp"

#include <functional>
#include <string>
#include <vector>

namespace shockdem::analysis {

struct WaveState {
    double us_m_s = 0.0;        // front speed relative to the undisturbed material ahead (lab speed: fit.speed)
    double up_m_s = 0.0;        // plateau particle velocity behind the wave, relative to the undisturbed state
    double sigma_xx_Pa = 0.0;   // plateau sigma_xx behind the wave (compression positive)
    double v_over_v0 = 1.0;     // rho0 / plateau density
    double pressure_Pa = 0.0;   // plateau EOS pressure
    // sigma_xx - p on the plateau (both absolute): the lattice's deviatoric stress along the load, which the
    // hydrodynamic picture (sigma_xx = p) does not have (docs/shock-analysis.md).
    double deviator_Pa = 0.0;
    // Plateau epsilon mass fraction and temperature behind the wave: absolute values (not jumps from the state
    // ahead, unlike up and sigma_xx), since the phase and T of the shocked state are what a Hugoniot table lists.
    double lambda = 0.0;
    double temperature_K = 0.0;
    LineFit fit;                // the front fit (points, residual)
};

struct ShockMeasurement {
    std::vector<WaveState> waves;  // 1 = leading wave
    WaveState final_state;         // behind all waves (us_m_s: the single wave's speed, or the Rayleigh-line speed)
    int snapshots_used = 0;
    // Snapshots left out at the end because the leading wave had reached the body's far face (the state ahead no longer
    // at rest): the row is measured before that; 0 when the run ended first.
    int snapshots_past_far_face = 0;
    double t_first_s = 0.0, t_last_s = 0.0;  // the fitted window
    std::string note;              // why fewer waves / snapshots than expected, if so
    // Set by run::judge_shock (run/shock_acceptance.hpp): empty for a usable Hugoniot row, else why the numbers
    // are not one (they are kept for inspection, never printed as a row).
    std::string refused;
};

struct ShockOptions {
    FrontOptions fronts;
    double rho0_kg_m3 = 0.0;
    // Snapshots earlier than this are not fitted (the waves form and separate after impact).
    double t_min_s = 0.0;
    int min_snapshots = 3;
};

// Waves are counted in the latest snapshot with a valid undisturbed state ahead (the state at rest of the earliest
// snapshot after t_min: later snapshots whose state ahead moves, the leading wave having reached the body's far face,
// are left out and counted); each wave's speed is fitted
// over the snapshots that show that many waves; plateau states are averaged over the last third of those.
ShockMeasurement measure_shock(const std::vector<Profile>& profiles, const ShockOptions& opt);

// Rayleigh line of a measured (us, up) from the state at rest: sigma = rho0 us up, V/V0 = 1 - up/us.
inline double rayleigh_stress(double rho0, double us, double up) { return rho0 * us * up; }
inline double rayleigh_volume_ratio(double us, double up) { return 1.0 - up / us; }

// The shock state on a static stress-strain curve sigma(V/V0) (compression positive) reached from rest with
// particle velocity up: solves sigma(a) (1 - a) = rho0 up^2 for a in (a_min, 1) (GSL Brent).
struct RayleighState {
    double v_over_v0 = 1.0, sigma_Pa = 0.0, us_m_s = 0.0;
};
RayleighState shock_state_on_curve(const std::function<double(double)>& sigma_of_a, double rho0, double up,
                                   double a_min = 0.55);

} // namespace shockdem::analysis
