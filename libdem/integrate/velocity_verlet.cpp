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

DriftOutcome kickDriftWrap(Particles& p, const KickFactors& k, const LeesEdwardsBox& box,
                           double* ref_x, double* ref_y, bool pending_half_kick,
                           simd::ParticleRecord* records) {
    using simd::Reg;
    using simd::RegMask;
    constexpr int W = 8; // one register of particles
    const std::size_t n = p.size();
    const std::size_t full = n / W * W;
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
    const double* __restrict radius = p.radius.data();
    const double* __restrict mass = p.mass.data();
    constexpr double kLargest = std::numeric_limits<double>::max();
    const auto ld = [](const double* a) {
        Reg v;
        __builtin_memcpy(&v, a, sizeof v);
        return v;
    };
    const auto st = [](double* a, Reg v) { __builtin_memcpy(a, &v, sizeof v); };
    const RegMask magnitude = RegMask{} + 0x7fffffffffffffffLL;

    // Branch-free, a register of particles at a time; a wrap moves a particle and its reference
    // alike, so the displacement is measured before it. The few that left the cell wrap after.
    DriftLanes all;
#pragma omp parallel
    {
        DriftLanes mine;
#pragma omp for schedule(static) nowait
        for (std::size_t i = 0; i < full; i += W) {
            const Reg fxi = ld(fx + i), fyi = ld(fy + i), tqi = ld(torque + i);
            const Reg kvi = ld(kv + i), ksi = ld(ks + i);
            Reg vxi = ld(vx + i), vyi = ld(vy + i), wi = ld(omega + i);
            if (pending_half_kick) {
                vxi = vxi + kvi * fxi;
                vyi = vyi + kvi * fyi;
                wi = wi + ksi * tqi;
            }
            vxi = vxi + kvi * fxi;
            vyi = vyi + kvi * fyi;
            const Reg xi = ld(x + i) + dt * vxi, yi = ld(y + i) + dt * vyi;
            wi = wi + ksi * tqi;
            st(vx + i, vxi);
            st(vy + i, vyi);
            st(omega + i, wi);
            st(x + i, xi);
            st(y + i, yi);
            const RegMask size = reinterpret_cast<RegMask>(xi + yi + vxi + vyi + wi) & magnitude;
            mine.non_finite |= ~(reinterpret_cast<Reg>(size) <= kLargest);
            mine.outside |= (xi < xlo) | (xi >= xhi) | (yi < ylo) | (yi >= yhi);
            const Reg dx = xi - ld(ref_x + i), dy = yi - ld(ref_y + i);
            const Reg d2 = dx * dx + dy * dy;
            mine.max_sq = mine.max_sq < d2 ? d2 : mine.max_sq;
            simd::storeRecords(records + i, xi, yi, vxi, vyi, wi, ld(radius + i), ld(mass + i));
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
        if (pending_half_kick) {
            vx[i] += kv[i] * fx[i];
            vy[i] += kv[i] * fy[i];
            omega[i] += ks[i] * torque[i];
        }
        vx[i] += kv[i] * fx[i];
        vy[i] += kv[i] * fy[i];
        x[i] += dt * vx[i];
        y[i] += dt * vy[i];
        omega[i] += ks[i] * torque[i];
        non_finite = non_finite || !(std::fabs(x[i] + y[i] + vx[i] + vy[i] + omega[i]) <= kLargest);
        outside = outside || x[i] < xlo || x[i] >= xhi || y[i] < ylo || y[i] >= yhi;
        const double dx = x[i] - ref_x[i], dy = y[i] - ref_y[i];
        max_sq = std::max(max_sq, dx * dx + dy * dy);
        records[i] = {x[i], y[i], vx[i], vy[i], omega[i], radius[i], mass[i], 0.0};
    }
    const bool finite = !non_finite;
    if (outside && finite) {
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            if (x[i] >= xlo && x[i] < xhi && y[i] >= ylo && y[i] < yhi) continue;
            const LeesEdwardsBox::Shift s = box.wrap(x[i], y[i], vx[i]);
            ref_x[i] += s.dx;
            ref_y[i] += s.dy;
            records[i] = {x[i], y[i], vx[i], vy[i], omega[i], radius[i], mass[i], 0.0};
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
