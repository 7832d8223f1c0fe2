#pragma once
// One running system: the particles, the sheared box, the compiled contact law, the neighbour list
// with its contact history, and the sampled observables of the last sample step. A time step is
// kick-drift, wrap, list check, forces (virials only when a sample is due), kick, measurement.
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/model_parameters.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/contact/force_field.hpp"
#include "libdem/engine/integrate/velocity_verlet.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/neighbor/skin_policy.hpp"
#include "libdem/engine/observe/measure.hpp"
#include "libdem/engine/observe/virial_sample.hpp"
#include "libdem/engine/parallel/team.hpp"
#include "libdem/engine/sim/record_halo.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <vector>

namespace dem {

struct SimulationSettings {
    double skin = 0.3;    ///< Verlet skin [d0]; the largest, where it adapts (adaptive_skin_from)
    int profile_bins = 0; ///< bins of V_x(y) for the kinetic stress; 0 = about 2 d0 wide
    double drag = 0.0; ///< extra viscous force -drag * v (preparation only, as LAMMPS fix viscous)
    /// Guard: a sampled overlap (d_ij - r) / d_ij above this stops the run (0: no limit).
    double max_overlap_fraction = 0.6;
    /// Skip neighbour slots that cannot have closed in since the list was built (no bit changes;
    /// false visits every slot, as a reference for that claim).
    bool skip_unreachable_slots = true;
    /// Kernel positions from which the pair kernel runs its large-system variant (prefetches,
    /// eta_n from the masses; no bit changes: ForceField::kLargeSystemPositions).
    std::size_t large_system_from = ForceField::kLargeSystemPositions;
    /// Systems of this many particles and more take each list's skin from how long the last one
    /// lived (SkinPolicy; a function of the trajectory, recorded in checkpoints).
    std::size_t adaptive_skin_from = SkinPolicy::kAdaptiveFrom;
    std::int64_t skin_target_lifetime = SkinPolicy::kTargetLifetime; ///< steps (tests shorten it)
    /// Fixed shares of the particles, one per OpenMP thread (a check that the split changes no
    /// bit); empty, the shares follow the threads' measured speeds.
    std::vector<double> thread_shares;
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
    ///
    /// Inside, the particles are stored in the neighbour list's kernel order (a spatial order,
    /// renewed at every build), whatever the order of their ids, so that each thread's particles
    /// are neighbours in space and in memory and one pass over them serves integrator and kernel.
    /// Everything the class hands out (particles(), records, pressures) is in id order.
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
    void restoreNeighborList(const NeighborList::BuildRecord& record);
    /// The neighbour list's build record, by particle in id order (as checkpoints store it).
    NeighborList::BuildRecord neighborListRecord() const;
    /// One velocity Verlet step; `sample` computes the virials and observables at the new step.
    /// Throws NumericalFailure when a position or velocity becomes non-finite, or a sampled
    /// overlap exceeds the guard.
    void step(bool sample);
    /// `steps` steps without a sample: the same bits as as many step(false) calls, faster. Between
    /// list builds the steps run inside one parallel region, each thread advancing and evaluating
    /// its own share of the particles, with one light barrier per step in place of two OpenMP
    /// regions; what a thread reads of another's particles comes through a halo (RecordHalo).
    /// Throws as step() does.
    void advance(std::int64_t steps);

    /// The particles in ascending id order. The mutable form lets a caller change the state
    /// before the next setup() or step(), which take the changes over.
    const Particles& particles() const;
    Particles& particles();
    const LeesEdwardsBox& box() const { return box_; }
    LeesEdwardsBox& box() { return box_; }
    const NeighborList& neighborList() const { return list_; }
    const ForceField& forceField() const { return force_field_; }
    std::int64_t stepCount() const { return box_.step(); }
    std::size_t particleCount() const { return particles_.size(); }

    /// Observables of the last sampled evaluation.
    const Observables& observables() const { return observables_; }
    /// Whether sampled evaluations from now on also record the interacting pairs and their forces
    /// (a frame's pairs); off, the next sample has none.
    void recordPairs(bool on);
    /// The interacting pairs of the last sampled evaluation (FramePair), ordered by ids; none
    /// when it did not record them.
    const std::optional<std::vector<FramePair>>& pairs() const { return pairs_; }
    /// p_i^(c) of the last sampled evaluation, by storage index (ascending id order).
    std::vector<double> particlePressure() const;
    double kineticEnergyPerParticle() const;
    void setDrag(double drag) { settings_.drag = drag; }

private:
    /// Bring the initial positions into the primary cell (before any list exists).
    void wrapIntoBox();
    void checkFinite() const;
    void checkOverlap() const;
    void evaluate(bool sample, bool update_history);
    /// After a sampled evaluation: its pairs from the list entries, while the list is current.
    void takePairs();
    /// The rest of a step after its drift pass: the checks, the list, the forces, and the sample.
    void finishStep(const DriftOutcome& drift, bool sample);
    /// What a run of unsampled steps by a team of threads did: `completed` whole steps, then,
    /// when `interrupted`, the drift pass of one more, which needs a list build or found a
    /// non-finite value (finishStep() with `drift` completes it).
    struct TeamSteps {
        std::int64_t completed = 0;
        bool interrupted = false;
        DriftOutcome drift;
    };
    /// Up to `steps` unsampled steps inside one parallel region, until the list must be rebuilt.
    TeamSteps runTeamSteps(std::int64_t steps);
    /// The shares a team of `team` threads starts from: the settings' fixed ones, else the last
    /// team's learned ones, else none (equal).
    std::vector<double> fixedOrLearnedShares(int team) const;
    /// Steps between two looks at the threads' speeds.
    static constexpr std::int64_t kBalanceSteps = 16;
    /// Reach refresh (NeighborList::refreshReach) inside a team run: once the reach bound has
    /// grown to kReachRefreshApproach (d0), and at least kReachRefreshMinSteps apart. A refresh
    /// changes no bit, only which slots are read; thresholds from a fifth of this one to twice it
    /// gained alike (journal: docs/notes/2026-12-performance-experiments.md, "The reach refresh").
    static constexpr double kReachRefreshApproach = 0.01;
    static constexpr std::int64_t kReachRefreshMinSteps = 8;
    /// Before using particles_: take over what a caller changed through particles().
    void absorbChanges();
    /// After changing particles_: particles() must be refreshed.
    void stateChanged() { by_id_view_stale_ = true; }
    /// Rebuild the neighbour list and store the particles in its kernel order.
    void rebuildList();
    /// Renumber the storage (and everything stored by particle) to the list's kernel order, and
    /// gather the kernel's records.
    void adoptKernelOrder();
    /// Copy the dynamic state (x, y, vx, vy, omega) from the records into particles_.
    void syncParticles();

    Particles particles_; ///< in the internal order: the list's kernel order, renewed per build
    std::vector<std::uint32_t> by_id_; ///< by_id_[m]: internal index of the m-th particle by id
    mutable Particles by_id_view_;     ///< particles() (id order)
    mutable bool by_id_view_stale_ = true;
    bool by_id_view_changed_ = false; ///< particles() was handed out for changing
    LeesEdwardsBox box_;
    ForceField force_field_;
    SimulationSettings settings_;
    NeighborList list_;
    SkinPolicy skin_policy_;
    KickFactors kick_factors_;
    /// The pair kernel's copy of the particles, index for index. Between samples the drift pass
    /// advances the records alone, and they hold the dynamic state (x, y, vx, vy, omega):
    /// particles_ has it too only while soa_current_ (syncParticles() brings it over). During a
    /// team run it holds the threads' halos beyond the kernel positions (RecordHalo).
    std::vector<simd::ParticleRecord> records_;
    bool soa_current_ = true;
    /// The last step's second half-kick is owed: the next step's drift pass applies it (one pass
    /// over the particles instead of two), or set-up and sampled steps before they look at the
    /// state. particles() hands out the state with it applied.
    bool half_kick_pending_ = false;
    /// Renumbering scratch (adoptKernelOrder), kept for its capacity.
    Particles renumbered_;
    std::vector<double> renumbered_doubles_;
    std::vector<std::uint32_t> renumbered_indices_;
    /// What crosses between the threads of a team (its imports kept for the next run).
    parallel::RecordHalo halo_{0};
    /// The threads' shares of the blocks that the last team arrived at (its measured speeds).
    std::vector<double> learned_shares_;
    /// Steps since the team last compared its threads' speeds, each thread's busy seconds, and
    /// the last comparison's imbalance, if it was one.
    struct BalanceClock {
        std::int64_t steps = 0;
        std::vector<double> busy;
        parallel::SustainedImbalance imbalance;
    };
    BalanceClock balance_;
    ParticleVirials virials_;
    FlowProfile profile_;
    Observables observables_;
    std::optional<std::vector<FramePair>> pairs_;
};

/// The largest radius in a particle set.
double maxRadius(const Particles& p);

} // namespace dem
