#pragma once
// LAMMPS data files, atom_style sphere: "Atoms # sphere" rows `id type diameter density x y z
// [ix iy iz]` and "Velocities" rows `id vx vy vz wx wy wz`. As LAMMPS read_data does, mass is
// density * (4/3) pi r^3 even in 2D (only `set density/disc` uses pi r^2), so one file gives the
// same masses in both codes. A triclinic tilt xy is the Lees-Edwards offset of the file's state.
#include "libdem/core/particles.hpp"

#include <ostream>
#include <string>

namespace dem {

struct LammpsData {
    Particles particles; ///< sorted by id
    double xlo = 0.0, xhi = 0.0, ylo = 0.0, yhi = 0.0, zlo = -0.5, zhi = 0.5;
    double xy = 0.0;
    bool has_velocities = false;
};

/// Throws std::runtime_error "FILE:LINE: what is wrong" for unreadable or malformed files.
LammpsData readLammpsData(const std::string& path);

/// Writes a data file LAMMPS and readLammpsData read back; the tilt is the offset mapped into
/// [-Lx/2, Lx/2) as LAMMPS requires. Numbers in full double precision.
void writeLammpsData(std::ostream& out, const Particles& p, double xlo, double ylo, double lx,
                     double ly, double offset, const std::string& title);

/// Density that LAMMPS turns back into `mass` for a sphere of `radius`.
double lammpsDensity(double mass, double radius);
double lammpsMass(double density, double radius);

} // namespace dem
