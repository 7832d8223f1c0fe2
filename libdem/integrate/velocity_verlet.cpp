#include "libdem/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <cmath>

namespace dem {
namespace {
// LAMMPS fix nve/sphere "disc": inertia factor 1/2 in I = factor m r^2.
constexpr double kDiscInertiaFactor = 0.5;
} // namespace

KickFactors kickFactors(const Particles& p, double dt) {
    const double dtf = 0.5 * dt;
    const double dtfrotate = dtf / kDiscInertiaFactor;
    KickFactors k;
    k.dt = dt;
    k.velocity.resize(p.size());
    k.spin.resize(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
        k.velocity[i] = dtf / p.mass[i];
        k.spin[i] = dtfrotate / (p.radius[i] * p.radius[i] * p.mass[i]);
    }
    return k;
}

DriftOutcome kickDriftWrap(Particles& p, const KickFactors& k, const LeesEdwardsBox& box,
                           double* ref_x, double* ref_y) {
    const std::size_t n = p.size();
    const double dt = k.dt;
    const double xlo = box.xlo(), xhi = box.xlo() + box.lx();
    const double ylo = box.ylo(), yhi = box.ylo() + box.ly();
    bool finite = true;
    double max_sq = 0.0;
#pragma omp parallel for schedule(static) reduction(&& : finite) reduction(max : max_sq)
    for (std::size_t i = 0; i < n; ++i) {
        p.vx[i] += k.velocity[i] * p.fx[i];
        p.vy[i] += k.velocity[i] * p.fy[i];
        p.x[i] += dt * p.vx[i];
        p.y[i] += dt * p.vy[i];
        p.omega[i] += k.spin[i] * p.torque[i];
        finite = finite && std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i]);
        if (!(p.x[i] >= xlo && p.x[i] < xhi && p.y[i] >= ylo && p.y[i] < yhi)) {
            const LeesEdwardsBox::Shift s = box.wrap(p.x[i], p.y[i], p.vx[i]);
            ref_x[i] += s.dx;
            ref_y[i] += s.dy;
        }
        const double dx = p.x[i] - ref_x[i];
        const double dy = p.y[i] - ref_y[i];
        max_sq = std::max(max_sq, dx * dx + dy * dy);
    }
    return {finite, max_sq};
}

void kick(Particles& p, const KickFactors& k) {
    const std::size_t n = p.size();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        p.vx[i] += k.velocity[i] * p.fx[i];
        p.vy[i] += k.velocity[i] * p.fy[i];
        p.omega[i] += k.spin[i] * p.torque[i];
    }
}

} // namespace dem
