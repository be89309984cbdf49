#pragma once
// Turns a validated deck into a DEM simulation through the mechanics API (dem::build_flyer_plate /
// build_wall_impact, dem::Simulation). The only place that maps deck vocabulary onto mechanics parameters.
#include "analysis/free_surface.hpp"
#include "coupling/transition_coupling.hpp"
#include "dem/geometry/polycrystal.hpp"
#include "dem/simulation.hpp"
#include "io/deck.hpp"
#include "ranks/slab_domain.hpp"

#include <cstdint>
#include <functional>
#include <memory>

namespace shockdem::run {

struct BuiltSimulation {
    // A decomposed simulation's domain (ranks/slab_domain.hpp; null: one process), before `sim`: it outlives it.
    std::unique_ptr<ranks::SlabDomain> domain;
    std::unique_ptr<dem::Simulation> sim;
    std::unique_ptr<coupling::TransitionCoupling> coupling;  // the transition (material.transition = true), else null
    double rho0_kg_m3 = 0.0;      // initial phase density
    std::int32_t analysed_body = 0;  // the body the shock runs into toward +x (target, or the wall-impact body)
    double impact_speed_m_s = 0.0;
    // setup = "polycrystal": the builder's grains, flags and statistics (its config moved into sim), else null.
    std::shared_ptr<const dem::PolycrystalModel> polycrystal;
    // The analysed body's rear free face, chosen in the whole model's initial configuration (its slots: the global
    // order of a decomposed simulation).
    analysis::FreeSurfaceProbe face;
};

// decompose: one simulation over the MPI ranks of this launch (every rank builds the whole model and steps its slab;
// ranks/slab_domain.hpp), else the whole model here.
// edit_config (may be empty): changes the built configuration before the simulation is made from it (a decomposed
// restart puts the checkpoint's elements and bonds there); the free face is chosen before it.
BuiltSimulation build_simulation(const io::Deck& deck, bool decompose = false,
                                 const std::function<void(dem::Configuration&)>& edit_config = {});

// The deck's configuration alone (its builder; the Simulation not yet made): what a decomposed run spreads over ranks.
struct BuiltConfiguration {
    dem::Configuration config;
    std::int32_t analysed_body = 0;
    std::shared_ptr<const dem::PolycrystalModel> polycrystal;  // setup = "polycrystal" (its config moved out)
};
BuiltConfiguration build_configuration(const io::Deck& deck);

// The mechanics parameters a deck asks for (exposed for tests and the verification cases).
dem::SimulationParams simulation_params(const io::Deck& deck);
// The polycrystal builder's parameters (setup = "polycrystal"; the body moves at -impact_speed).
dem::PolycrystalParams polycrystal_params(const io::Deck& deck);
// The EOS data the deck's bond law is built from: the initial phase, and the product where the transition is on.
dem::BondLawMaterial bond_law_material(const io::Deck& deck);
// The transition parameters a deck asks for (defaults from its material file).
coupling::TransitionParams transition_params(const io::Deck& deck);

} // namespace shockdem::run
