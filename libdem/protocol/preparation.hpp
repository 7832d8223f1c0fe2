#pragma once
// The paper's preparation protocol: random placement at packing fraction phi in a square box, then
// relaxation of the purely repulsive system (attraction off, friction and normal damping as in the
// run) by damped dynamics with an extra viscous force -drag v (LAMMPS fix viscous), until the
// kinetic energy per particle sum m v^2 / 2N falls below the threshold (paper: 1e-8 kn d0^2).
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/model_parameters.hpp"
#include "libdem/core/neighbor_list_record.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/sim/simulation.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace dem {

struct PreparationSettings {
    int n = 8192;
    double phi = 0.80;
    double diameter_ratio = 1.4; ///< large/small diameter; 50:50 mixture, m proportional to d^2
    std::uint64_t seed = 1;
    double ke_threshold = 1e-8; ///< per particle [kn d0^2]
    double drag = 0.5;          ///< [m0 sqrt(kn/m0)]
    std::int64_t max_steps = 2000000;
    double skin = 0.3;
    double dt = 2.5e-3;
};

struct PreparedState {
    Particles particles;
    double box_length = 0.0;
    std::vector<ContactRecord> history; ///< springs of the relaxed contacts, kept for the shear run
    std::int64_t relaxation_steps = 0;
    double kinetic_energy_per_particle = 0.0;
};

/// Square box side for N disks of the 50:50 mixture at packing fraction phi.
double boxLengthFor(int n, double phi, double diameter_ratio);

/// Random, uniform placement (ids 1..N, the first floor(N/2) small), zero velocities.
Particles placeRandomly(int n, double box_length, double diameter_ratio, std::uint64_t seed);

/// The relaxation of a placement, one step at a time: it can stop at any step, be saved as a
/// checkpoint (its Simulation's state, springs and list) and be continued from one, ending in the
/// same prepared state bit for bit as a relaxation that never stopped.
class Relaxation {
public:
    /// A new random placement at rest, its forces set up.
    Relaxation(const PreparationSettings& s, const ContactParameters& contact);
    /// Continues a relaxation saved after `step` steps: `particles` (placement ids), `box` (its
    /// step is `step`), springs and list as checkpointOf() captured them.
    Relaxation(const PreparationSettings& s, const ContactParameters& contact,
               const Particles& particles, const LeesEdwardsBox& box,
               const std::vector<ContactRecord>& springs, const NeighborListRecord* list,
               std::int64_t step);

    /// Relaxation steps until relaxed (true) or until `stop()` answers true, asked after every
    /// step (false). Throws std::runtime_error after max_steps in all without relaxing, or on a
    /// non-finite kinetic energy. `progress(step, ke)` every 1000 steps.
    bool run(const std::function<bool()>& stop,
             const std::function<void(std::int64_t, double)>& progress = {});
    std::int64_t step() const { return step_; }
    double kineticEnergyPerParticle() const { return ke_; }
    bool relaxed() const { return relaxed_; }
    const Simulation& simulation() const { return *sim_; }
    /// The prepared state (once relaxed): velocities and spins zeroed, disks renumbered.
    PreparedState finish() const;

private:
    PreparationSettings settings_;
    double box_length_ = 0.0;
    std::unique_ptr<Simulation> sim_;
    std::int64_t step_ = 0;
    double ke_ = 0.0;
    bool relaxed_ = false;
};

/// Placement followed by relaxation; `progress(step, ke_per_particle)` is called now and then.
/// The relaxed disks are renumbered 1..N in spatial (boustrophedon cell) order.
/// Relaxed means sum m v^2 / 2N below the threshold while falling (placement starts at rest, where
/// it is small before anything has moved), or exactly zero. Throws std::runtime_error when
/// max_steps pass without reaching the threshold. Velocities and spins are zeroed at the end, so
/// shear starts from rest.
PreparedState prepare(const PreparationSettings& s, const ContactParameters& contact,
                      const std::function<void(std::int64_t, double)>& progress = {});

} // namespace dem
