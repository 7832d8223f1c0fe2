#pragma once
// Stored frames as a LAMMPS text dump (the format of `dump custom`), for OVITO, MDAnalysis and
// LAMMPS's own read_dump / rerun.
//
// One block per frame:
//   ITEM: TIMESTEP              the frame's shear step
//   ITEM: NUMBER OF ATOMS
//   ITEM: BOX BOUNDS xy xz yz pp pp pp
//     xlo_bound xhi_bound xy    LAMMPS's bounding-box convention: xlo_bound = xlo + min(0, xy),
//     ylo_bound yhi_bound xz    xhi_bound = xhi + max(0, xy) (xz = yz = 0), so a reader recovers
//     zlo zhi yz                xlo = xlo_bound - min(0, xy) and xhi = xhi_bound - max(0, xy)
//   ITEM: ATOMS id type radius x y z vx vy omegaz fx fy tqz pressure
// The tilt xy is the frame's Lees-Edwards offset centred into [-Lx/2, Lx/2) (LAMMPS's range for a
// triclinic box; the same lattice as the stored offset in [0, Lx), since they differ by Lx); z is
// the slab -0.5 <= z <= 0.5 with every z = 0. Positions are the stored ones, in the rectangular
// primary cell xlo <= x < xlo + Lx, a periodic image of the tilted cell's point. Rows are sorted by
// id; every real number is printed with %.17g, so text reads back to the same doubles (the box up
// to the rounding of the reader's own xlo_bound - min(0, xy)).
#include "libdem/format/records.hpp"

#include <cstdio>

namespace dem::analysis {

/// The tilt written for `frame`: its offset centred into [-Lx/2, Lx/2) (exact: one subtraction
/// of Lx from an offset in [Lx/2, Lx) loses nothing).
double lammpsDumpTilt(const Frame& frame);

/// Appends one dump block for `frame` to `out`; throws std::runtime_error when writing fails.
/// (A C stream: a dump of many frames is millions of numbers, and %.17g is the contract.)
void writeLammpsDumpFrame(std::FILE* out, const Frame& frame);

} // namespace dem::analysis
