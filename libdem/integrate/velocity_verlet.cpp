#include "libdem/integrate/velocity_verlet.hpp"

namespace dem {
namespace {
// LAMMPS fix nve/sphere "disc": inertia factor 1/2 in I = factor m r^2.
constexpr double kDiscInertiaFactor = 0.5;
} // namespace

void kickDrift(Particles& p, double dt) {
    const double dtf = 0.5 * dt;
    const double dtfrotate = dtf / kDiscInertiaFactor;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const double dtfm = dtf / p.mass[i];
        p.vx[i] += dtfm * p.fx[i];
        p.vy[i] += dtfm * p.fy[i];
        p.x[i] += dt * p.vx[i];
        p.y[i] += dt * p.vy[i];
        const double dtirotate = dtfrotate / (p.radius[i] * p.radius[i] * p.mass[i]);
        p.omega[i] += dtirotate * p.torque[i];
    }
}

void kick(Particles& p, double dt) {
    const double dtf = 0.5 * dt;
    const double dtfrotate = dtf / kDiscInertiaFactor;
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const double dtfm = dtf / p.mass[i];
        p.vx[i] += dtfm * p.fx[i];
        p.vy[i] += dtfm * p.fy[i];
        const double dtirotate = dtfrotate / (p.radius[i] * p.radius[i] * p.mass[i]);
        p.omega[i] += dtirotate * p.torque[i];
    }
}

} // namespace dem
