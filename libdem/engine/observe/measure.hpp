#pragma once
// What the engine measures at a sample step: the observables of core/observables.hpp from the state
// and the pair virials, and the per-particle conservative pressure p_i^(c).
#include "libdem/core/frame_pair.hpp"
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/observables.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/observe/virial_sample.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dem {

/// Settings of the local mean-flow profile V_x(y) used by the kinetic stress.
struct FlowProfile {
    int bins = 1; ///< equal-width bins along y; V_x is the mass-weighted mean vx of each bin
};

/// The observables (core/observables.hpp) from the state after the final half-kick of a sample step
/// and the virials the pair loop stored at that step. `visit`: the order in which per-particle
/// terms are summed (storage indices; null: storage order), so that the sums' bits do not depend on
/// how the particles are stored.
Observables measure(const Particles& p, const LeesEdwardsBox& box, const NeighborList& list,
                    const ParticleVirials& virials, const FlowProfile& profile,
                    const std::uint32_t* visit = nullptr);

/// p_i^(c) = (1/(pi d_i^2)) sum_j r_ij . F^(c)_ij (paper, "Real-space organization"), positive in
/// compression; the repulsive and attractive parts of W_i.
std::vector<double> particlePressure(const Particles& p, const ParticleVirials& virials);

/// The interacting pairs of the last sample that recorded entry forces
/// (ParticleVirials::recordEntryForces), one per pair with id_i < id_j, ordered by (id_i, id_j).
/// Call before the next list build: the entries are those of the sample's list.
std::vector<FramePair> sampledPairs(const Particles& p, const NeighborList& list,
                                    const ParticleVirials& virials);

} // namespace dem
