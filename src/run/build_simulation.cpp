#include "run/build_simulation.hpp"

#include "core/error.hpp"

#include <fmt/format.h>

namespace shockdem::run {
namespace {

// The lattice builders and the simulation check their own parameters but know no deck: name the deck key their
// message is about, so the user sees which line to change.
[[noreturn]] void rethrow_with_key(const io::Deck& d, const InputError& e) {
    const std::string what = e.what();
    std::string key = "geometry.element_diameter";
    // The angle first: "lattice angle 45 deg must be 0 or 30 (mod 60) to tile the y period" is the angle's fault, and
    // "angle 45 deg cannot tile a periodic y range" too; "a 30 deg lattice tiles a y period only if ..." is the width's.
    if (what.find("lattice angle") != std::string::npos || what.find("cannot tile") != std::string::npos)
        key = "geometry.lattice_angle_deg";
    else if (what.find("period") != std::string::npos || what.find("width") != std::string::npos) key = "geometry.width";
    else if (what.find("flyer length") != std::string::npos) key = "geometry.flyer_length";
    else if (what.find("angle") != std::string::npos) key = "geometry.lattice_angle_deg";
    else if (what.find("bond law") != std::string::npos || what.find("bond table") != std::string::npos) key = "bond_law.model";
    else if (what.find("thickness") != std::string::npos) key = "geometry.thickness";
    else if (what.find("relaxation time") != std::string::npos) key = "bond_law.relaxation_time";
    else if (what.find("flow stress") != std::string::npos) key = "bond_law.flow_stress";
    throw InputError(fmt::format("{}: {}", d.where(key), what));
}

} // namespace

dem::SimulationParams simulation_params(const io::Deck& d) {
    dem::SimulationParams p;
    p.bond_law.kind = d.bond_law.model == io::BondLawKind::UniaxialTabulated ? dem::BondLawKind::UniaxialTabulated
                                                                             : dem::BondLawKind::HydrostaticMurnaghan;
    p.bond_law.calibration_angle_deg = d.bond_law.calibration == io::CalibrationOrientation::RowsAlongY ? 30.0 : 0.0;
    p.damping_fraction = d.bond_law.damping_ratio;
    p.courant = d.run.courant;
    p.bond_break_strain = d.bond_law.break_strain.value_or(0.0);
    p.plastic.enabled = d.bond_law.plastic_relaxation;
    p.plastic.flow_stress = d.bond_law.flow_stress_Pa;
    p.plastic.relaxation_time = d.bond_law.relaxation_time_s;
    p.plastic.mean_to_eos = d.bond_law.relax_mean_to_eos;
    if (d.material.transition)
        p.thermal_conductivity_W_mK =
            d.transition.thermal_conductivity_W_mK.value_or(d.material.data.material.thermal_conductivity_W_mK);
    if (d.boundary.left == io::LeftBoundary::Wall) {
        p.wall.kind = d.boundary.wall == io::WallKind::Reflecting ? dem::WallKind::Reflecting : dem::WallKind::Mirror;
        p.wall.x = 0.0;
    }
    if (d.boundary.left == io::LeftBoundary::Piston) {
        // The piston drives the leftmost body (the flyer) at a prescribed velocity: an infinitely heavy flyer.
        p.piston.enabled = true;
        p.piston.body = 0;
        p.piston.vx = d.boundary.piston_speed_m_s;
    }
    return p;
}

coupling::TransitionParams transition_params(const io::Deck& d) {
    const auto& m = d.material.data.material;
    coupling::TransitionParams t;
    t.order = d.transition.order.value_or(m.kinetics_order);
    t.T_initial_K = m.T0_K;
    // The absolute tolerances follow rtol in the engine's documented ratios (kinetics_settings.hpp).
    t.kinetics.rtol = d.transition.rtol;
    t.kinetics.atol_lambda = 1.0e-3 * d.transition.rtol;
    t.kinetics.atol_dT_K = d.transition.rtol;
    t.kinetics.exact_branch_steps = d.transition.exact_branch_steps;
    t.tau_s = d.transition.tau_s;
    t.restart_every_steps = d.run.checkpoint_every_steps;
    return t;
}

namespace {
// What every body builder (flyer plate, wall impact, polycrystal) takes from the deck the same way.
template <class BodyParams>
void set_body_fields(BodyParams& p, const io::Deck& d) {
    p.width = d.geometry.width_m;
    p.diameter = d.geometry.element_diameter_m;
    p.thickness = d.geometry.thickness_m;
    p.density = d.material.initial_phase().data().rho0_kg_m3;
    p.temperature_K = d.material.data.material.T0_K;
}
} // namespace

dem::PolycrystalParams polycrystal_params(const io::Deck& d) {
    dem::PolycrystalParams pp;
    set_body_fields(pp, d);
    pp.length = d.geometry.body_length_m;
    pp.grains = d.grains.count;
    pp.seed = d.grains.seed;
    pp.filler_ratio = d.grains.filler_ratio;
    pp.gap_tolerance = d.grains.gap_tolerance;
    pp.fixed_angle_deg = d.grains.angle_deg;
    pp.wall_layer_columns = static_cast<std::size_t>(d.grains.wall_layer_columns);
    pp.impact_speed = d.geometry.impact_speed_m_s;
    return pp;
}

dem::BondLawMaterial bond_law_material(const io::Deck& d) {
    dem::BondLawMaterial m;
    m.parent = d.material.initial_phase().cold();  // transition off: the bodies stay in their initial phase
    if (d.material.transition) m.product = d.material.data.material.product.cold();
    return m;
}

BuiltSimulation build_simulation(const io::Deck& d, bool decompose,
                                 const std::function<void(dem::Configuration&)>& edit_config) {
    // A Vinet / BM3 phase runs in the DEM with Option A' (its bond law is calibrated on the phase's cold curve); Option A
    // (the Murnaghan closed form) refuses it in dem::make_bond_law, and the study's Eqs. 9-10 (Murnaghan only) are
    // refused by thermo::Phase, so a non-Murnaghan phase always comes with the Mie-Grueneisen coupling.
    // A Mie-Grueneisen material's thermal pressure is the coupling's (it carries the temperatures): without the
    // transition's element model the DEM would silently use the cold curve alone.
    if (d.material.data.material.parent.thermal().model != thermo::ThermalModel::StudyEqs9_10 && !d.material.transition &&
        !d.cold_mechanics_baseline)
        throw InputError(fmt::format("{}: the material's thermal_pressure = \"mie-gruneisen\" needs the element model "
                                     "(a [transition] section): without it the DEM has no temperatures",
                                     d.where("material.file")));
    const thermo::Phase& phase = d.material.initial_phase();
    BuiltSimulation b;
    b.rho0_kg_m3 = phase.data().rho0_kg_m3;
    b.impact_speed_m_s = d.geometry.impact_speed_m_s;
    if (decompose) {
        // What a decomposed simulation does not support yet (dem/simulation.hpp), named by its key before anything is
        // built.
        const auto refuse = [&](const char* key, const char* what) {
            throw InputError(fmt::format("{}: {} on a run decomposed over MPI ranks is not supported yet (run it on one "
                                         "rank)",
                                         d.where(key), what));
        };
        if (d.bond_law.plastic_relaxation) refuse("bond_law.plastic_relaxation", "plastic relaxation");
        if (d.boundary.left == io::LeftBoundary::Piston) refuse("boundary.left", "a piston");
        if (d.material.transition &&
            d.material.data.material.parent.thermal().model != thermo::ThermalModel::StudyEqs9_10)
            refuse("material.file", "a thermal pressure (a Mie-Grueneisen material)");
    }
    BuiltConfiguration c = build_configuration(d);
    b.analysed_body = c.analysed_body;
    b.polycrystal = std::move(c.polycrystal);
    b.face = analysis::FreeSurfaceProbe(c.config.particles, b.analysed_body, 0.51 * d.geometry.element_diameter_m);
    if (edit_config) edit_config(c.config);
    const dem::BondLawMaterial m = bond_law_material(d);
    try {
        if (decompose) {
            b.domain = std::make_unique<ranks::SlabDomain>(c.config);
            dem::Configuration mine = b.domain->owned_configuration(c.config);
            c.config = dem::Configuration{};  // the whole model is no longer needed
            b.sim = std::make_unique<dem::Simulation>(std::move(mine), m, simulation_params(d), b.domain.get());
        } else {
            b.sim = std::make_unique<dem::Simulation>(std::move(c.config), m, simulation_params(d));
        }
    } catch (const InputError& e) {
        rethrow_with_key(d, e);
    }
    if (d.material.transition) {
        // On the elements the model works on (a decomposed simulation: the owned ones; dem/simulation.hpp).
        b.coupling = std::make_unique<coupling::TransitionCoupling>(d.material.data.material, transition_params(d),
                                                                    b.sim->element_particles());
        b.coupling->initialise(b.sim->element_particles());
        b.sim->set_element_model(b.coupling.get());
        b.sim->refresh();
    }
    return b;
}

BuiltConfiguration build_configuration(const io::Deck& d) {
    BuiltConfiguration b;
    dem::Configuration& config = b.config;
    if (d.geometry.setup == io::SetupKind::FlyerPlate) {
        dem::FlyerPlateParams fp;
        set_body_fields(fp, d);
        fp.flyer_length = d.geometry.flyer_length_m;
        fp.target_length = d.geometry.target_length_m;
        fp.angle_deg = d.geometry.lattice_angle_deg;
        fp.impact_speed = d.boundary.left == io::LeftBoundary::Piston ? d.boundary.piston_speed_m_s : d.geometry.impact_speed_m_s;
        fp.bonded_interface = d.geometry.bonded_interface;
        try {
            config = dem::build_flyer_plate(fp);
        } catch (const InputError& e) {
            rethrow_with_key(d, e);
        }
        b.analysed_body = 1;
    } else if (d.geometry.setup == io::SetupKind::Polycrystal) {
        auto model = std::make_shared<dem::PolycrystalModel>(dem::build_polycrystal(polycrystal_params(d)));
        config = std::move(model->config);
        model->config = dem::Configuration{};
        b.polycrystal = std::move(model);
        b.analysed_body = 0;
    } else {
        dem::WallImpactParams wp;
        set_body_fields(wp, d);
        wp.length = d.geometry.body_length_m;
        wp.angle_deg = d.geometry.lattice_angle_deg;
        wp.impact_speed = d.geometry.impact_speed_m_s;
        try {
            config = dem::build_wall_impact(wp);
        } catch (const InputError& e) {
            rethrow_with_key(d, e);
        }
        b.analysed_body = 0;
    }
    return b;
}

} // namespace shockdem::run
