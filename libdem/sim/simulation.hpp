#pragma once
// One running system: the particles, the sheared box, the compiled contact law, the neighbour list
// with its contact history, and the sampled observables of the last sample step. A time step is
// kick-drift, wrap, list check, forces (virials only when a sample is due), kick, measurement.
#include "libdem/box/lees_edwards_box.hpp"
#include "libdem/contact/force_field.hpp"
#include "libdem/integrate/velocity_verlet.hpp"
#include "libdem/neighbor/neighbor_list.hpp"
#include "libdem/observe/observables.hpp"
#include "libdem/observe/virial_sample.hpp"
#include "libdem/params/model_parameters.hpp"
#include "libdem/state/particles.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

namespace dem {

struct SimulationSettings {
    double skin = 0.3;    ///< Verlet skin [d0]
    int profile_bins = 0; ///< bins of V_x(y) for the kinetic stress; 0 = about 2 d0 wide
    double drag = 0.0; ///< extra viscous force -drag * v (preparation only, as LAMMPS fix viscous)
    /// Guard: a sampled overlap (d_ij - r) / d_ij above this stops the run (0: no limit).
    double max_overlap_fraction = 0.6;
    /// Skip neighbour slots that cannot have closed in since the list was built (no bit changes;
    /// false visits every slot, as a reference for that claim).
    bool skip_unreachable_slots = true;
};

/// The state became unphysical (non-finite values, or an overlap past the guard); the message
/// names the step and the particle(s).
class NumericalFailure : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Simulation {
public:
    /// Validates the state (finite, positive radii and masses, ascending unique ids) and builds the
    /// first neighbour list. Throws std::invalid_argument naming the culprit.
    Simulation(Particles particles, LeesEdwardsBox box, const ContactParameters& contact,
               const SimulationSettings& settings);

    /// Restore tangential springs (from a file or a preparation) before setup().
    void importHistory(const std::vector<ContactRecord>& records);
    std::vector<ContactRecord> exportHistory() const;

    /// Forces and torques of the current state without advancing the springs, as LAMMPS does when
    /// a run starts. Velocities are the full-step ones.
    void setup(bool sample);
    /// Rebuild the neighbour list a checkpoint recorded (before importHistory): the restarted run
    /// then sums its forces in the interrupted run's order.
    void restoreNeighborList(const NeighborList::BuildRecord& record) {
        list_.restore(particles_, box_, record);
    }
    /// One velocity Verlet step; `sample` computes the virials and observables at the new step.
    /// Throws NumericalFailure when a position or velocity becomes non-finite, or a sampled
    /// overlap exceeds the guard.
    void step(bool sample);

    const Particles& particles() const { return particles_; }
    Particles& particles() { return particles_; }
    const LeesEdwardsBox& box() const { return box_; }
    LeesEdwardsBox& box() { return box_; }
    const NeighborList& neighborList() const { return list_; }
    const ForceField& forceField() const { return force_field_; }
    std::int64_t stepCount() const { return box_.step(); }

    /// Observables of the last sampled evaluation.
    const Observables& observables() const { return observables_; }
    /// p_i^(c) of the last sampled evaluation, by storage index (ascending id order).
    std::vector<double> particlePressure() const {
        return dem::particlePressure(particles_, virials_);
    }
    double kineticEnergyPerParticle() const;
    void setDrag(double drag) { settings_.drag = drag; }

private:
    void wrapIntoBox();
    void checkFinite() const;
    void checkOverlap() const;
    void evaluate(bool sample, bool update_history);

    Particles particles_;
    LeesEdwardsBox box_;
    ForceField force_field_;
    SimulationSettings settings_;
    NeighborList list_;
    KickFactors kick_factors_;
    ParticleVirials virials_;
    FlowProfile profile_;
    Observables observables_;
};

/// The largest radius in a particle set.
double maxRadius(const Particles& p);

} // namespace dem
