#pragma once
// Chooses, once at set-up, the compiled pair kernel for the effects a scene uses (attraction,
// damping, friction) and runs it. Nothing is decided per pair.
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/model_parameters.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/observe/virial_sample.hpp"
#include "libdem/engine/simd/lanes.hpp"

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
    ///  - prefetches the data of the blocks ahead (pair_kernel.hpp): beyond the caches the kernel
    ///    waits for its neighbours' records; in them the prefetches are extra instructions only;
    ///  - computes eta_n per pair from the masses instead of reading it from a per-entry table
    ///    (ViscousNormalDampingFromMasses; the same bits): one division more per pair is cheaper
    ///    than streaming the table from memory, and dearer than reading it from the caches.
    /// Neither changes a bit, so the threshold is a tuning for the caches of the machine it was
    /// measured on: it lies between the largest size that ran faster without the variant and the
    /// smallest that ran faster with it (journal: docs/notes/2026-12-code-comment-figures.md).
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
