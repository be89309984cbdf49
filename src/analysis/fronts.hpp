#pragma once
// Wave fronts in a 1D profile of a body into which waves run toward +x (the undisturbed "ahead" state is at
// the right end): plateaus of particle velocity, and the front of each wave at the x where the velocity
// crosses the midpoint between the plateau ahead of it and the plateau behind it. For a single wave into
// material at rest that is the study's criterion (half the plateau velocity, Fig. 6); with several plateaus
// (an elastic/P1 wave and a transformation wave) there is one front per step.
//
// Plateau finding: a bin is flat when the velocity range over a window of +-`window` bins is below
// `flat_fraction` of the profile's total velocity range; runs of at least `min_plateau_bins` flat bins are
// plateaus; neighbouring plateaus whose levels differ by less than `merge_fraction` of the total range are
// one plateau (ringing behind a front).
#include "analysis/profile.hpp"

#include <vector>

namespace shockdem::analysis {

struct FrontOptions {
    int window = 2;
    double flat_fraction = 0.06;
    int min_plateau_bins = 4;
    double merge_fraction = 0.15;
    double min_jump_m_s = 1.0;  // below this total range the body is undisturbed: no waves
};

struct Plateau {
    double x_left = 0.0, x_right = 0.0;  // centres of its first and last bins
    double up_m_s = 0.0;                 // mean particle velocity (lab frame)
    double sigma_xx_Pa = 0.0;
    double density_kg_m3 = 0.0;
    double pressure_Pa = 0.0;
    double lambda = 0.0;         // mean of the bins' mass-weighted epsilon fraction
    double temperature_K = 0.0;  // mean of the bins' mass-weighted temperature
    int bins = 0;
};

struct Front {
    double x_m = 0.0;
    double level_m_s = 0.0;  // the crossing level (midpoint of the two plateaus)
};

struct WaveProfile {
    double time_s = 0.0;
    std::vector<Plateau> plateaus;  // from ahead (rightmost) to behind; plateaus[0] is the undisturbed state
    std::vector<Front> fronts;      // fronts[k] separates plateaus[k] and plateaus[k + 1]
    std::size_t waves() const { return fronts.size(); }
};

WaveProfile find_fronts(const Profile& p, const FrontOptions& opt = {});

// Least-squares line x = x0 + speed * t.
struct LineFit {
    double speed = 0.0, intercept = 0.0;
    double rms_residual = 0.0;
    int points = 0;
};
LineFit fit_line(const std::vector<double>& t, const std::vector<double>& x);

} // namespace shockdem::analysis
