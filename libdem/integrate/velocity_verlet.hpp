#pragma once
// Velocity Verlet for translation and rotation of disks, as LAMMPS fix nve/sphere (disc):
// v += (dt/2) f/m; x += dt v; omega += (dt/2) tau/I before the force evaluation, and
// v += (dt/2) f/m; omega += (dt/2) tau/I after it. I = m r^2 / 2. Units: sqrt(m0/kn) for dt.
#include "libdem/state/particles.hpp"

namespace dem {

/// First half-kick and drift (positions are not wrapped here).
void kickDrift(Particles& p, double dt);
/// Second half-kick, with the forces of the new positions.
void kick(Particles& p, double dt);

} // namespace dem
