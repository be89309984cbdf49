#pragma once
// The DEM mechanics: a Configuration, a bond law, damping, boundaries and a velocity-Verlet stepper with a
// fixed time step. Nothing here knows about iron, files or the CLI; per-element physics plugs in through
// ElementModel (element_model.hpp).
//
// One step (t -> t + dt):
//   1. half kick   v += (dt/2) f / m                       (piston elements: v = prescribed)
//   2. drift       x += dt v, wrap y; reflecting wall
//   3. ElementModel::advance (if set): lambda, T, radius ... from every element's volume ratio J at t + dt (when the
//      model asks: VolumeRatioCalculator, strain.hpp) and the heating of the force evaluation at t; the change of the
//      pair energy it causes at fixed positions (new radius / lambda against the old) is accumulated as model work
//      (model_work.hpp). A model that applies a thermal pressure (element_model.hpp) gets J always, and the work of
//      the thermal-pressure forces, sum_i p_i (V_i(t + dt) - V_i(t - dt)) / 2 with the p_i of the forces at t,
//      is booked as thermal work (Totals::thermal_work) before advance() sets the new p_i
//   4. contacts    rebuild the candidate list (contact_search.hpp) when a non-candidate pair may have come into touch
//                  since the last build (per-element margins, pairs.hpp)
//   4b. plastic    (option, plastic_relaxation.hpp) the bonds' rest lengths relax toward the hydrostatic state at
//                  fixed positions; the released energy is heat (added to this step's dissipated_power)
//   5. forces      (force_evaluation.hpp) bonds (tension + compression) + contacts (compression only) + mirror wall,
//                  central damping f = -c_n v_n with v_n from the half-step velocities; dissipated power per element;
//                  heat conduction per touching pair from the temperatures (heat_conduction.hpp), if enabled;
//                  with a thermal-pressure model, the forces of Particles::thermal_pressure from the J sums of step 3
//                  (thermal_pressure_forces.hpp)
//   6. half kick   v += (dt/2) f / m; optional bond breaking; t += dt
//
// Threads (OpenMP, dem/threads.hpp): steps 1-5 run in parallel from min_parallel_elements() elements (core/parallel.hpp),
// with results bit-identical for any thread count: forces in two passes (per-pair values, then each element
// sums its own pairs in a fixed order, force_pass.hpp) and sums over fixed blocks (block_sum.hpp).
//
// Time step: dt = courant * d / c_L (c_L the lattice's small-strain longitudinal speed, bond_law.hpp).
// The linear lattice is stable up to dt = 2/omega_max = (sqrt3/2) d/c_L (courant 0.866); compression
// stiffens bonds (K(p) = K_T + beta p: about 4.5x at V/V0 = 0.7, omega 2.1x), so the default 0.1 keeps a
// factor > 4 of margin at V/V0 = 0.7 and gives energy errors ~1e-5 of the impact energy (verification
// dem.energy). An explicit dt overrides it.
//
// Damping: c_n = damping_fraction * 2 sqrt(k0 m_ij), k0 = h * rest stiffness of the parent law, m_ij the reduced
// mass: a fraction of the pair's critical damping at rest, so it is resolution independent. Bonds store it;
// contacts and the mirror wall compute it from the same formula (the wall with the element's own mass).
//
// Restart: visit_state() names every piece of state (particles, bonds, contact candidates and their reference
// positions, forces, step, time, accumulated energies, dt). Writing and reading use the same function; after
// reading, call state_restored(). A run continued from restored state is bit-identical to an uninterrupted one.
#include "dem/bond_law.hpp"
#include "dem/boundaries.hpp"
#include "dem/contact_search.hpp"
#include "dem/diagnostics.hpp"
#include "dem/domain.hpp"
#include "dem/element_model.hpp"
#include "dem/force_evaluation.hpp"
#include "dem/geometry/lattice.hpp"
#include "dem/model_work.hpp"
#include "dem/plastic_relaxation.hpp"
#include "dem/strain.hpp"
#include "dem/thermal_pressure_forces.hpp"

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace shockdem::dem {

struct SimulationParams {
    BondLawParams bond_law;
    double damping_fraction = 0.0;   // of the pair's critical damping; >= 0
    double courant = 0.1;            // dt = courant * d / c_L, 0 < courant < 0.866
    double dt = 0.0;                 // [s]; > 0 overrides courant
    WallParams wall;                 // left wall (default none: free)
    PistonParams piston;             // default off
    double skin_fraction = 0.25;     // neighbour skin as a fraction of the nominal diameter
    double margin_fraction = 0.70;   // contact search range beyond touching, fraction of d (>= skin; pairs.hpp:
                                     // below a lattice's sqrt3 - 1 = 0.73, so a lattice has no near pairs)
    double bond_break_strain = 0.0;  // 0: bonds never break; > 0: a bond breaks when l/l0 - 1 exceeds it
    // > 0: heat conduction between touching elements through Particles::temperature (heat_conduction.hpp),
    // written to Particles::heat_power at every force evaluation [W/(m K)].
    double thermal_conductivity_W_mK = 0.0;
    // Plastic relaxation of the lattice stress through per-bond rest lengths (plastic_relaxation.hpp); default off.
    PlasticParams plastic;
};


// Homogeneous uniaxial strain along x at a constant engineering strain rate (the `ramp` command): every element's x
// follows x = x_ref + (X - x_ref) a(t), a(t) = 1 - rate (t - t_start), with vx = (x - x_ref) da/dt / a and vy = 0
// (X: its x at t_start). The forces do not move the elements; they give the stress, the damping heat and, with the
// element model, the transition. In a perfect periodic lattice that is the dynamics' own answer (every element alike);
// in a polycrystal it is the iso-strain (Taylor) bound: no element relaxes relative to the affine field.
struct UniaxialStrainRamp {
    double x_ref_m = 0.0;            // the fixed plane
    double strain_rate_per_s = 0.0;  // -da/dt > 0: compression
    double t_start_s = 0.0;
};

class Simulation {
public:
    // Validates params (InputError on non-physical values), builds the law, sets dt and the bond damping,
    // finds contacts and evaluates the initial forces. `material.parent` must be the phase of the
    // configuration (its rho0 fixes c_L). Throws InputError if the configuration is empty.
    //
    // domain (non-owning; null: one process): a simulation decomposed over processes (domain.hpp), constructed on each
    // from its owned elements (collective); the domain adds their ghosts and every bond of an owned element before the
    // contacts and forces. The mechanics only, so far: no element model, plastic relaxation, piston or prescribed
    // motion (InputError). Stepping is then collective, and the owned elements' state is bit-identical to the
    // undecomposed run's for any process count (bond breaking included).
    Simulation(Configuration config, const BondLawMaterial& material, const SimulationParams& params,
               Domain* domain = nullptr);

    void step();
    void advance(std::int64_t n_steps);
    // n_steps of the prescribed motion `ramp` instead of the kick-drift (the rest of the step as advance()).
    void advance_prescribed(std::int64_t n_steps, const UniaxialStrainRamp& ramp);

    double time() const { return time_; }
    std::int64_t step_index() const { return step_; }
    double dt() const { return dt_; }
    double wave_speed() const { return c_L_; }   // small-strain c_L of the lattice [m/s]
    double diameter() const { return diameter_; }
    double thickness() const { return thickness_; }

    const Particles& particles() const { return p_; }
    // Mutable access between steps (initial fields, the coupling). Changing x/y/radius directly is allowed;
    // call refresh() afterwards so contacts and forces follow.
    Particles& particles() { return p_; }
    const Box& box() const { return box_; }
    // The bonds, including those broken since the last contact rebuild that are not yet removed, listed in
    // BondList::dead (they act as absent; pairs.hpp).
    const BondList& bonds() const { return bonds_; }
    const ContactList& contacts() const { return contacts_; }
    const BondLaw& bond_law() const { return law_; }
    const BondLawMaterial& material() const { return material_; }
    const SimulationParams& params() const { return params_; }
    std::int64_t broken_bonds() const { return broken_bonds_; }
    // The plastic relaxation (its per-element tau and mean stress of the last step); meaningful when enabled.
    const PlasticRelaxation& plastic_relaxation() const { return plastic_; }

    // Non-owning; nullptr removes it. On a decomposed simulation the model works on element_particles() (no thermal
    // pressure yet: InputError), and its fields are copied to the owned elements' slots and their ghosts now.
    void set_element_model(ElementModel* m);
    // The elements an element model works on: every element (one process), or a decomposed simulation's owned
    // elements alone, as a model of their own (in global order; ownership is fixed, so their order never changes).
    // The stepper gives them the heating of each force evaluation and, after each advance(), copies their lambda,
    // radius, temperature and pressures to the owned elements' slots and the ghosts (their pair laws' inputs). Build
    // the model from these and set its initial fields here, before set_element_model().
    Particles& element_particles() { return domain_ != nullptr ? model_view_ : p_; }
    const Particles& element_particles() const { return domain_ != nullptr ? model_view_ : p_; }

    const Domain* domain() const { return domain_; }

    // Rebuilds contacts and recomputes forces from the current positions/velocities (after external edits).
    void refresh();

    // Energies (potential by one pass over the pairs) and momentum.
    Totals totals() const;
    // Stress, J and EOS pressure per element (Particles::pressure is left to the caller / the coupling). A decomposed
    // simulation's are right for its owned elements (all their pairs are here), not for the ghosts.
    ElementDiagnostics element_diagnostics() const;

    // Checkpointing: v(name, value&) for std::vector<double|int32_t|uint32_t|int64_t>&, double& and
    // std::int64_t&. Write: the visitor stores each; read: it replaces each (resizing vectors).
    template <class Visitor>
    void visit_state(Visitor&& v) {
        remove_dead_bonds();  // a checkpoint holds live bonds only (the same physics: pairs.hpp, BondList::dead)
        v("particles/x", p_.x); v("particles/y", p_.y);
        v("particles/vx", p_.vx); v("particles/vy", p_.vy);
        v("particles/fx", p_.fx); v("particles/fy", p_.fy);
        v("particles/mass", p_.mass); v("particles/cell_area", p_.cell_area);
        v("particles/radius", p_.radius); v("particles/radius0", p_.radius0);
        v("particles/body", p_.body); v("particles/grain", p_.grain); v("particles/id", p_.id);
        v("particles/lambda", p_.lambda); v("particles/temperature", p_.temperature);
        v("particles/pressure", p_.pressure);
        v("particles/thermal_pressure", p_.thermal_pressure);
        v("particles/dissipated_power", p_.dissipated_power);
        v("particles/dissipated_energy", p_.dissipated_energy);
        v("particles/heat_power", p_.heat_power);
        v("bonds/i", bonds_.i); v("bonds/j", bonds_.j); v("bonds/damping", bonds_.damping);
        v("bonds/ref_dx", bonds_.ref_dx); v("bonds/ref_dy", bonds_.ref_dy);
        if (params_.plastic.enabled) {  // absent from a default checkpoint (its file is unchanged)
            v("bonds/plastic_strain", bonds_.plastic_strain); v("bonds/rest_factor", bonds_.rest_factor);
        }
        v("contacts/i", contacts_.i); v("contacts/j", contacts_.j);
        v("contacts/wall", contacts_.wall); v("contacts/radius_ref", contacts_.radius_ref);
        v("contacts/travel", contacts_.travel); v("contacts/builds", contacts_.builds);
        v("contacts/x_ref", contacts_.x_ref); v("contacts/y_ref", contacts_.y_ref); v("contacts/reach", contacts_.reach);
        v("contacts/min_reach", contacts_.min_reach); v("contacts/slack", contacts_.slack);
        v("contacts/near_i", contacts_.near_i); v("contacts/near_j", contacts_.near_j);
        v("contacts/far_reach", contacts_.far_reach); v("contacts/promoted", contacts_.promoted);
        v("box/y_lo", box_.y_lo); v("box/y_hi", box_.y_hi);
        v("time", time_); v("step", step_); v("dt", dt_);
        v("dissipated_total", dissipated_total_); v("piston_work", piston_work_);
        v("piston_power", piston_power_prev_);
        v("broken_bonds", broken_bonds_);
        v("model_work", model_work_);
        v("thermal_work", thermal_work_);
        v("thermal/volume_ratio_previous", volume_ratio_previous_);  // J at t - dt (empty without a thermal pressure)
    }
    // A decomposed simulation's checkpoint (collective; simulation_whole_state.cpp): the whole model's state under
    // visit_state()'s names, as one process would hold it. On the first process: the owned elements' values of every
    // per-element array in the whole model's order, the bonds and the contact lists as one process lists them (each
    // pair taken from the process of its first end), the accumulated energies and counts summed over processes (their
    // last bits depend on the process count), the rest as every process has it; empty on the others.
    using StateValue = std::variant<std::vector<double>, std::vector<std::int32_t>, std::vector<std::uint32_t>,
                                    std::vector<std::int64_t>, double, std::int64_t>;
    using NamedState = std::vector<std::pair<std::string, StateValue>>;
    NamedState gather_whole_state();
    // The inverse, on a decomposed simulation built from that whole state's elements and bonds: this process's part of
    // it (its elements' values, the contact lists' pairs with an owned end in the whole list's order, the sums on the
    // first process and zero elsewhere, the rest as given), then state_restored(). InputError where the whole state
    // does not fit (sizes, indices).
    void take_whole_state(const NamedState& whole);
    // The elements and bonds of a whole state (what a decomposed simulation is partitioned from: its particles, its
    // bond list with the reference vectors, its box; diameter, thickness and density this simulation's).
    Configuration configuration_of(const NamedState& whole) const;
    // After the domain was repartitioned (its local set: the new owned elements alone), this process's part of the
    // whole state it was repartitioned from: the owned elements, then the ghosts and bonds of a rehalo, then
    // take_whole_state(). Collective; the state is the same to the bit (a load balance moves no physics). An element
    // model must be set again afterwards on element_particles() (its elements changed).
    void adopt_whole_state(const NamedState& whole);
    // The whole model's slot of each of element_particles() (a decomposed simulation's owned elements; one process:
    // 0 .. n-1).
    std::vector<std::uint32_t> element_global_slots() const;

    // Heap bytes by structure (capacities; `bench mechanics --memory`): the element state, the bonds and contacts with
    // their indices, and each pass's caches. The element model's own memory (the coupling, the kinetics) is not here.
    struct MemoryPart {
        const char* name;
        std::size_t bytes;
    };
    std::vector<MemoryPart> memory_use() const;
    // Re-derives caches (inverse masses, the pair lists' CSR and incidence) after visit_state() has read a checkpoint.
    void state_restored();

private:
    void advance_steps(std::int64_t n_steps, const UniaxialStrainRamp* ramp);  // ramp: null for the dynamics
    void compute_forces();  // every force (and damping power / heat when enabled)
    ForceScene force_scene() const;
    void rebuild_contacts();
    // A decomposed simulation's ghosts for a rebuild with these search parameters (Domain::rehalo); when they changed,
    // the slots' derived state follows (bond damping, the owned slots, J's shapes, the caches).
    void take_ghosts(const ContactSearchParams& sp);
    ContactSearchParams search_params(bool with_range) const;
    void break_bonds();
    void remove_dead_bonds();  // the dead bonds out of the list (pairs.hpp, BondList::dead)
    void derive_caches();
    void sort_bonds();
    void fill_bond_damping();  // each bond's c_n from its elements' masses
    double piston_power() const;

    Particles p_;
    Box box_;
    BondList bonds_;
    ContactList contacts_;
    BondLawMaterial material_;
    SimulationParams params_;
    BondLaw law_;
    double diameter_ = 0, thickness_ = 0, density_ = 0;
    double dt_ = 0, c_L_ = 0, time_ = 0;
    std::int64_t step_ = 0;
    double dissipated_total_ = 0, piston_work_ = 0;
    double piston_power_prev_ = 0;  // piston power at the current forces (state)
    std::int64_t broken_bonds_ = 0;
    std::vector<std::uint32_t> broken_scratch_;  // break_bonds(): the broken bonds of a step (not state)
    // Removing up to this many bonds updates the bond index in place (PairIndex::remove_pairs: a pass over the
    // index per broken bond); more: the index is rebuilt (one scatter).
    static constexpr std::size_t kBreaksIndexedInPlace = 8;
    double model_work_ = 0;  // accumulated pair-energy change caused by the element model [J] (state)
    double thermal_work_ = 0;  // accumulated work of the thermal-pressure forces [J] (state)
    double k0_ = 0;  // rest bond stiffness h * |phi'(1)| [N/m]
    ElementModel* model_ = nullptr;
    Domain* domain_ = nullptr;  // null: one process
    // The decomposed simulation's cell-grid frame and ghost layer (domain.hpp), both from every process's elements.
    GridFrame domain_frame() const;
    // The element model's view of a decomposed simulation (element_particles()): the owned elements' slots, their
    // fields, the J and damping power handed to the model, and the empty pair lists of its StepContext (the view's
    // elements are not the pair lists' slots).
    std::vector<std::uint32_t> owned_slots_;
    Particles model_view_;
    std::vector<double> view_J_, view_damping_;
    BondList view_bonds_;
    ContactList view_contacts_;
    void advance_owned_model(bool wants_J);
    void publish_model_fields();  // the view's lambda, radius, T, p, p_th to the owned slots; the ghosts' from them
    void fill_model_view();       // every field of the owned slots to the view
    void take_whole_fields(const NamedState& whole, bool particles_only);  // take_whole_state() without its restore
    // caches
    std::vector<double> inv_mass_;
    ContactSearch search_;
    ForceEvaluation forces_;
    ModelWorkLedger ledger_;
    PlasticRelaxation plastic_;
    std::vector<double> plastic_heat_;  // per element, the step's released plastic energy [J]
    double uniform_radius_ = 0.0;  // > 0: all elements share this radius and no model can change it
    bool mixed_ = false;  // evaluate the product phase (a model is set or some lambda != 0)
    // Per step, for the element model: J of every element (when it asks).
    VolumeRatioCalculator volume_ratio_calc_;
    std::vector<double> volume_ratio_;
    std::vector<double> dissipation_part_;  // the step's damping work per block of elements (block_sum.hpp's blocks)
    // The thermal pressure (the model applies one): its force pass; volume_ratio_ and the calculator's sums are those
    // of the current positions and bonds while thermal_strain_current_ (else taken before they are used); J at the
    // step's start and the step's work per element.
    bool thermal_ = false;
    bool thermal_strain_current_ = false;
    ThermalPressureForces thermal_forces_;
    std::vector<double> volume_ratio_start_, thermal_work_element_;
    std::vector<double> volume_ratio_previous_;  // J at the previous step (state: the thermal work's centred dV)
    void ensure_thermal_strain();
};

} // namespace shockdem::dem
