#pragma once
// Chooses, once at set-up, the compiled pair kernel for the effects a scene uses (attraction,
// damping, friction) and runs it. Nothing is decided per pair.
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/observe/virial_sample.hpp"
#include "libdem/core/model_parameters.hpp"
#include "libdem/engine/simd/lanes.hpp"
#include "libdem/core/particles.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace dem {

class ForceField {
public:
    /// Throws std::invalid_argument naming the parameters of an invalid combination.
    ForceField(const ContactParameters& params, double dt);

    /// Forces and torques at the current positions (velocities are the half-step ones inside a
    /// step, the full ones at set-up). `sample` non-null fills the per-particle virials.
    /// `update_history` false evaluates the tangential springs without advancing them, as LAMMPS
    /// does during run set-up.
    /// The kernel reads the particles as `records`, in the list's kernel order (padding included),
    /// which the caller keeps current (gatherRecords, or the integrator's drift pass).
    void compute(const std::vector<simd::ParticleRecord>& records, Particles& p,
                 const LeesEdwardsBox& box, NeighborList& list, ParticleVirials* sample,
                 bool update_history);

    /// What compute() does once per list build (eta_n = m_red gamma_n of every list entry), for
    /// callers of computeBlocks. Throws std::logic_error when the records do not fit the list.
    void prepare(const std::vector<simd::ParticleRecord>& records, const NeighborList& list);
    /// compute() for the blocks [block_begin, block_end) of the list alone, after prepare(), for
    /// a thread of a team that has split the blocks: it writes the forces (and virials) of those
    /// blocks' particles and their springs, nothing else. `approach`: the list's approach bound
    /// (NeighborList::approach(), or the team's copy of it). `sample` must be sized already.
    void computeBlocks(const std::vector<simd::ParticleRecord>& records, Particles& p,
                       const LeesEdwardsBox& box, NeighborList& list, ParticleVirials* sample,
                       bool update_history, std::size_t block_begin, std::size_t block_end,
                       double approach) const;

    const ContactParameters& parameters() const { return params_; }
    double dt() const { return dt_; }
    bool needsHistory() const { return params_.hasFriction(); }
    /// Largest interaction distance for particles of radius up to `max_radius`.
    double interactionRange(double max_radius) const {
        return params_.rangeFactor() * 2.0 * max_radius;
    }
    /// The effects compiled into the selected kernel, e.g. "repulsion+attraction+damping+friction".
    std::string kernelName() const;

    using Kernel = void (*)(const ForceField&, const simd::ParticleRecord*, const double*,
                            Particles&, const LeesEdwardsBox&, NeighborList&, ParticleVirials*,
                            std::size_t, std::size_t, double, bool);
    /// From this many kernel positions (3 MiB of records) the system is large: its data no
    /// longer fit in the caches, and the kernel
    ///  - prefetches the data of the blocks ahead (dem-sim, one thread, ns per particle-step,
    ///    interleaved: N = 524288 33 -> 24, 131072 30 -> 21, but 8192 6 % slower, where the data
    ///    are in cache already; see pair_kernel.hpp);
    ///  - computes eta_n per pair from the masses instead of reading it from a per-entry table
    ///    (ViscousNormalDampingFromMasses; the same bits). Measured with it at every size:
    ///    N = 524288 28.3 -> 26.7, 65536 21.8 -> 21.4, but 8192 about 3 % slower in the force
    ///    evaluation (one division more per pair).
    /// A tuning for this machine's caches, between the sizes measured on either side of it (both
    ///  variants interleaved, one thread, ns per particle-step): N = 32768 relaxed 23.8-24.2
    ///  against 24.5-24.9 with it, sheared 25.1-25.6 against 27.1-27.5; N = 65536 relaxed
    ///  28.0-29.0 against 26.4-26.8, sheared 29.7-33.2 against 27.6-28.9, two threads 12.3-12.7
    ///  against 12.0-12.2 (a slow phase of the VM; see docs/architecture.md).
    static constexpr std::size_t kLargeSystemPositions = 49152;
    /// Moves that threshold (a check that both variants give the same bits, or a tuning).
    void setLargeSystemFrom(std::size_t positions) { large_system_from_ = positions; }
    bool largeSystem(const NeighborList& list) const {
        return list.kernelOrder().size() >= large_system_from_;
    }

private:
    ContactParameters params_;
    double dt_;
    Kernel kernels_[2][2][2];              ///< [sheared][sample][update_history]
    Kernel large_system_kernels_[2][2][2]; ///< the same, for large systems
    std::size_t large_system_from_ = kLargeSystemPositions;
    /// eta_n = m_red gamma_n of every list entry, for the list of build eta_n_build_.
    std::vector<double> eta_n_;
    std::int64_t eta_n_build_ = -1;
};

/// The kernel's records of the particles, in the list's kernel order (padding included).
void gatherRecords(const Particles& p, const NeighborList& list,
                   std::vector<simd::ParticleRecord>& records);

} // namespace dem
