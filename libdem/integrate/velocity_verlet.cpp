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

namespace {

/// Per-thread results of the drift pass; every combination (or, max) is order-independent.
struct DriftLanes {
    simd::RegMask non_finite{}, outside{};
    simd::Reg max_sq{};
    void merge(const DriftLanes& o) {
        non_finite |= o.non_finite;
        outside |= o.outside;
        max_sq = max_sq < o.max_sq ? o.max_sq : max_sq;
    }
};

} // namespace

DriftOutcome kickDriftWrap(simd::ParticleRecord* records, const Particles& forces,
                           const KickFactors& k, const LeesEdwardsBox& box, double* ref_x,
                           double* ref_y, bool pending_half_kick) {
    using simd::Reg;
    using simd::RegMask;
    constexpr int W = 8; // one register of particles
    const std::size_t n = forces.size();
    const std::size_t full = n / W * W;
    const double dt = k.dt;
    const double xlo = box.xlo(), xhi = box.xlo() + box.lx();
    const double ylo = box.ylo(), yhi = box.ylo() + box.ly();
    const double* __restrict fx = forces.fx.data();
    const double* __restrict fy = forces.fy.data();
    const double* __restrict torque = forces.torque.data();
    const double* __restrict kv = k.velocity.data();
    const double* __restrict ks = k.spin.data();
    constexpr double kLargest = std::numeric_limits<double>::max();
    enum Field { X, Y, OMEGA, VY, VX, RADIUS, MASS, RADIUS_OMEGA }; // ParticleRecord's order

    // Branch-free, a register of particles at a time (records in, transposed to fields, and back);
    // a wrap moves a particle and its reference alike, so the displacement is measured before it.
    // The few that left the cell are wrapped after.
    DriftLanes all;
#pragma omp parallel
    {
        DriftLanes mine;
#pragma omp for schedule(static) nowait
        for (std::size_t i = 0; i < full; i += W) {
            Reg f[8];
            simd::loadFields(records + i, f);
            const Reg fxi = simd::loadReg(fx + i), fyi = simd::loadReg(fy + i),
                      tqi = simd::loadReg(torque + i);
            const Reg kvi = simd::loadReg(kv + i), ksi = simd::loadReg(ks + i);
            if (pending_half_kick) {
                f[VX] = f[VX] + kvi * fxi;
                f[VY] = f[VY] + kvi * fyi;
                f[OMEGA] = f[OMEGA] + ksi * tqi;
            }
            f[VX] = f[VX] + kvi * fxi;
            f[VY] = f[VY] + kvi * fyi;
            f[X] = f[X] + dt * f[VX];
            f[Y] = f[Y] + dt * f[VY];
            f[OMEGA] = f[OMEGA] + ksi * tqi;
            f[RADIUS_OMEGA] = f[RADIUS] * f[OMEGA];
            simd::storeFields(records + i, f);
            const Reg sum = f[X] + f[Y] + f[VX] + f[VY] + f[OMEGA];
            mine.non_finite |= ~(simd::abs(sum) <= kLargest);
            mine.outside |= (f[X] < xlo) | (f[X] >= xhi) | (f[Y] < ylo) | (f[Y] >= yhi);
            const Reg dx = f[X] - simd::loadReg(ref_x + i), dy = f[Y] - simd::loadReg(ref_y + i);
            const Reg d2 = dx * dx + dy * dy;
            mine.max_sq = mine.max_sq < d2 ? d2 : mine.max_sq;
        }
#pragma omp critical
        all.merge(mine);
    }
    bool non_finite = false, outside = false;
    double max_sq = 0.0;
    for (int l = 0; l < W; ++l) {
        non_finite = non_finite || all.non_finite[l] != 0;
        outside = outside || all.outside[l] != 0;
        max_sq = std::max(max_sq, all.max_sq[l]);
    }
    for (std::size_t i = full; i < n; ++i) { // the last partial register, one by one
        simd::ParticleRecord& r = records[i];
        if (pending_half_kick) {
            r.vx += kv[i] * fx[i];
            r.vy += kv[i] * fy[i];
            r.omega += ks[i] * torque[i];
        }
        r.vx += kv[i] * fx[i];
        r.vy += kv[i] * fy[i];
        r.x += dt * r.vx;
        r.y += dt * r.vy;
        r.omega += ks[i] * torque[i];
        r.radius_omega = r.radius * r.omega;
        non_finite = non_finite || !(std::fabs(r.x + r.y + r.vx + r.vy + r.omega) <= kLargest);
        outside = outside || r.x < xlo || r.x >= xhi || r.y < ylo || r.y >= yhi;
        const double dx = r.x - ref_x[i], dy = r.y - ref_y[i];
        max_sq = std::max(max_sq, dx * dx + dy * dy);
    }
    const bool finite = !non_finite;
    if (outside && finite) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            simd::ParticleRecord& r = records[i];
            if (r.x >= xlo && r.x < xhi && r.y >= ylo && r.y < yhi) continue;
            const LeesEdwardsBox::Shift s = box.wrap(r.x, r.y, r.vx);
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
