#pragma once
// Velocity Verlet for translation and rotation of disks, as LAMMPS fix nve/sphere (disc):
// v += (dt/2) f/m; x += dt v; omega += (dt/2) tau/I before the force evaluation, and
// v += (dt/2) f/m; omega += (dt/2) tau/I after it. I = m r^2 / 2. Units: sqrt(m0/kn) for dt.
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/neighbor/sheared_displacement.hpp"
#include "libdem/engine/simd/lanes.hpp"

#include <cstddef>
#include <vector>

namespace dem {

/// Per-particle kick factors, computed once per run with LAMMPS's divisions (dtf / m and
/// dtfrotate / (r^2 m)), so each step multiplies only: the same bits as dividing every step.
struct KickFactors {
    double dt = 0.0;
    std::vector<double> velocity; ///< (dt/2) / m
    std::vector<double> spin;     ///< (dt/2) / I
};
KickFactors kickFactors(const Particles& p, double dt);

/// What the first half of a step found, for the checks that follow it.
struct DriftOutcome {
    bool finite = true;        ///< every x, y, vx, vy, omega is finite
    DisplacementSpread spread; ///< of the sheared-frame displacements from the references
    /// The same from the reach references (the neighbour list's last reach refresh).
    DisplacementSpread reach_spread;
    /// The outcome of two parts of the particles together (order-independent).
    DriftOutcome merged(const DriftOutcome& other) const;
};

/// The start of a step, in one pass over the pair kernel's records (which carry the dynamic state
/// between samples: x, y, vx, vy, omega of particle i in records[i], its radius and mass beside):
/// the previous step's second half-kick when it was left pending (`pending_half_kick`), the first
/// half-kick and drift with the forces in `forces` (fx, fy, torque), the spread of the
/// sheared-frame displacements from the references `refs` and from `reach_refs` (see
/// sheared_displacement.hpp), and the periodic wrap into `box` (moving each wrapped particle's
/// references with it). The two half-kicks
/// stay two roundings, as in LAMMPS. Nothing is wrapped when a value is not finite (the caller
/// reports the particle).
DriftOutcome kickDriftWrap(simd::ParticleRecord* records, const Particles& forces,
                           const KickFactors& k, const LeesEdwardsBox& box,
                           const DisplacementReferences& refs,
                           const DisplacementReferences& reach_refs, bool pending_half_kick);
/// kickDriftWrap for the particles [begin, end) alone (begin a multiple of 8), for a thread of a
/// team that has split them: it reads and writes nothing outside its range.
DriftOutcome driftRange(simd::ParticleRecord* records, const Particles& forces,
                        const KickFactors& k, const LeesEdwardsBox& box,
                        const DisplacementReferences& refs,
                        const DisplacementReferences& reach_refs, bool pending_half_kick,
                        std::size_t begin, std::size_t end);
/// Second half-kick, with the forces of the new positions.
void kick(Particles& p, const KickFactors& k);

} // namespace dem
