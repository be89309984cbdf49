#pragma once
// shockdem converge: the options both kinds of deck share, and the polycrystal branch (cmd_converge_poly.cpp).
// Flyer and wall decks: run::convergence_study; polycrystal decks: run::poly_convergence_study.
#include "cli/common_options.hpp"
#include "run/convergence.hpp"

#include <string>
#include <vector>

namespace shockdem::cli {

struct ConvergeArgs {
    std::string deck;
    std::string speed;
    std::string courants = "0.2,0.1,0.05";  // polycrystal decks: no Courant sweep unless given
    std::string diameters = "18,9,4.5";     // polycrystal decks: 9,4.5,2.25 unless given
    std::string tau = "both";
    std::string format = "human";
    std::vector<std::string> sets;
    std::string jobs;  // empty: one run per hardware thread
    ThreadsOption threads;
    bool quick = false, quiet = false, tau_given = false, courants_given = false, diameters_given = false;
    // Polycrystal decks only.
    std::string seeds = "3", orders, out;
    bool no_png = false;
    std::vector<std::string> poly_only_given;  // the polycrystal-only options on the command line (refused on a flyer)
};

// Shared parsing: a comma-separated list of finite numbers, InputError naming `opt` otherwise.
std::vector<double> parse_number_list(const std::string& opt, const std::string& text, const char* unit);
// --courant / --diameters checked as for every deck: Courant in (0, 0.866), diameters > 0 (um -> m).
std::vector<double> parse_courants(const std::string& text);
std::vector<double> parse_diameters_m(const std::string& text);

// Shared formatting: a number with `digits` significant digits ("" if not finite); a resolution as a label
// ("C=0.1", "d=4.5um") or a CSV value (10 digits, diameters in um); a sweep's title from the base deck's resolution.
std::string converge_num(double v, int digits = 6);
std::string h_label(run::SweepKind k, double h);
std::string h_value(run::SweepKind k, double h);
struct SweepBase {
    double courant = 0.0, diameter_m = 0.0, tau_s = 0.0;
    run::TauRule tau_rule = run::TauRule::None;
};
std::string sweep_title(run::SweepKind kind, run::TauRule rule, const SweepBase& base);

void converge_poly_command(const ConvergeArgs& a, double speed_m_s, const std::string& command_line);

} // namespace shockdem::cli
