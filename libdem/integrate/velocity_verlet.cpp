#include "libdem/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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
    double* __restrict x = p.x.data();
    double* __restrict y = p.y.data();
    double* __restrict vx = p.vx.data();
    double* __restrict vy = p.vy.data();
    double* __restrict omega = p.omega.data();
    const double* __restrict fx = p.fx.data();
    const double* __restrict fy = p.fy.data();
    const double* __restrict torque = p.torque.data();
    const double* __restrict kv = k.velocity.data();
    const double* __restrict ks = k.spin.data();
    const double* __restrict rx = ref_x;
    const double* __restrict ry = ref_y;
    constexpr double kLargest = std::numeric_limits<double>::max();
    // Branch-free, so that it vectorises; a wrap moves a particle and its reference alike, so the
    // displacement is measured before it. The few particles that left the cell are wrapped after.
    int non_finite = 0;
    int outside = 0;
    double max_sq = 0.0;
#pragma omp parallel for simd schedule(static) reduction(|                                         \
                                                         : non_finite) reduction(|                 \
                                                                                 : outside)        \
    reduction(max                                                                                  \
              : max_sq)
    for (std::size_t i = 0; i < n; ++i) {
        vx[i] += kv[i] * fx[i];
        vy[i] += kv[i] * fy[i];
        x[i] += dt * vx[i];
        y[i] += dt * vy[i];
        omega[i] += ks[i] * torque[i];
        non_finite |=
            static_cast<int>(!(std::fabs(x[i] + y[i] + vx[i] + vy[i] + omega[i]) <= kLargest));
        outside |= static_cast<int>(x[i] < xlo) | static_cast<int>(x[i] >= xhi) |
                   static_cast<int>(y[i] < ylo) | static_cast<int>(y[i] >= yhi);
        const double dx = x[i] - rx[i];
        const double dy = y[i] - ry[i];
        max_sq = std::max(max_sq, dx * dx + dy * dy);
    }
    const bool finite = non_finite == 0;
    if (outside != 0 && finite) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            if (x[i] >= xlo && x[i] < xhi && y[i] >= ylo && y[i] < yhi) continue;
            const LeesEdwardsBox::Shift s = box.wrap(x[i], y[i], vx[i]);
            ref_x[i] += s.dx;
            ref_y[i] += s.dy;
        }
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
