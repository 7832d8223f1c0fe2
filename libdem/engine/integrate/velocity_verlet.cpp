#include "libdem/engine/integrate/velocity_verlet.hpp"

#include "libdem/engine/parallel/team.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <omp.h>

namespace dem {
namespace {
// LAMMPS fix nve/sphere "disc": inertia factor 1/2 in I = factor m r^2.
constexpr double kDiscInertiaFactor = 0.5;

/// DisplacementSpread lane by lane over a register of particles, reduced at the end (min and max
/// are exact, so the result does not depend on the lanes' order).
struct SpreadLanes {
    simd::Reg lo_x = simd::Reg{} + std::numeric_limits<double>::infinity(), hi_x = -lo_x;
    simd::Reg lo_y = lo_x, hi_y = hi_x;

    void include(simd::Reg dux, simd::Reg duy) {
        lo_x = dux < lo_x ? dux : lo_x;
        hi_x = dux > hi_x ? dux : hi_x;
        lo_y = duy < lo_y ? duy : lo_y;
        hi_y = duy > hi_y ? duy : hi_y;
    }
    DisplacementSpread reduced() const {
        DisplacementSpread spread;
        for (int l = 0; l < 8; ++l) {
            spread.include(lo_x[l], lo_y[l]);
            spread.include(hi_x[l], hi_y[l]);
        }
        return spread;
    }
};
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

DriftOutcome DriftOutcome::merged(const DriftOutcome& other) const {
    return {finite && other.finite, spread.merged(other.spread),
            reach_spread.merged(other.reach_spread)};
}

DriftOutcome driftRange(simd::ParticleRecord* records, const Particles& forces,
                        const KickFactors& k, const LeesEdwardsBox& box,
                        const DisplacementReferences& refs,
                        const DisplacementReferences& reach_refs, bool pending_half_kick,
                        std::size_t begin, std::size_t end) {
    using simd::Reg;
    using simd::RegMask;
    constexpr int W = 8; // one register of particles
    const std::size_t full = begin + (end - begin) / W * W;
    const double dt = k.dt;
    const double e = box.strain() - refs.reference_strain; // strain since the list's build
    const double e_reach = box.strain() - reach_refs.reference_strain; // since the reach refresh
    const double xlo = box.xlo(), xhi = box.xlo() + box.lx();
    const double ylo = box.ylo(), yhi = box.ylo() + box.ly();
    const double* __restrict fx = forces.fx.data();
    const double* __restrict fy = forces.fy.data();
    const double* __restrict torque = forces.torque.data();
    const double* __restrict kv = k.velocity.data();
    const double* __restrict ks = k.spin.data();
    const double* ref_x = refs.sheared_x; // moved below by refs.shift
    const double* ref_y = refs.y;
    const double* reach_ref_x = reach_refs.sheared_x; // likewise
    const double* reach_ref_y = reach_refs.y;
    constexpr double kLargest = std::numeric_limits<double>::max();
    enum Field { X, Y, OMEGA, VY, VX, RADIUS, MASS, RADIUS_OMEGA }; // ParticleRecord's order

    // Branch-free, a register of particles at a time (records in, transposed to fields, and back);
    // a wrap moves a particle and its references alike (the displacement is measured before it).
    // The few that left the cell are wrapped after. Every combination (or, min, max) of the lanes
    // is order-independent.
    RegMask non_finite{}, outside{};
    SpreadLanes build_lanes, reach_lanes;
    for (std::size_t i = begin; i < full; i += W) {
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
        non_finite |= ~(simd::abs(sum) <= kLargest);
        outside |= (f[X] < xlo) | (f[X] >= xhi) | (f[Y] < ylo) | (f[Y] >= yhi);
        build_lanes.include(shearedDisplacementX(f[X], f[Y], simd::loadReg(ref_x + i), e),
                            f[Y] - simd::loadReg(ref_y + i));
        reach_lanes.include(
            shearedDisplacementX(f[X], f[Y], simd::loadReg(reach_ref_x + i), e_reach),
            f[Y] - simd::loadReg(reach_ref_y + i));
    }
    bool any_non_finite = false, any_outside = false;
    for (int l = 0; l < W; ++l) {
        any_non_finite = any_non_finite || non_finite[l] != 0;
        any_outside = any_outside || outside[l] != 0;
    }
    DisplacementSpread spread = build_lanes.reduced(), reach_spread = reach_lanes.reduced();
    for (std::size_t i = full; i < end; ++i) { // the last partial register, one by one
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
        any_non_finite =
            any_non_finite || !(std::fabs(r.x + r.y + r.vx + r.vy + r.omega) <= kLargest);
        any_outside = any_outside || r.x < xlo || r.x >= xhi || r.y < ylo || r.y >= yhi;
        spread.include(shearedDisplacementX(r.x, r.y, ref_x[i], e), r.y - ref_y[i]);
        reach_spread.include(shearedDisplacementX(r.x, r.y, reach_ref_x[i], e_reach),
                             r.y - reach_ref_y[i]);
    }
    if (any_outside && !any_non_finite) {
        for (std::size_t i = begin; i < end; ++i) {
            simd::ParticleRecord& r = records[i];
            if (r.x >= xlo && r.x < xhi && r.y >= ylo && r.y < yhi) continue;
            const LeesEdwardsBox::Shift s = box.wrap(r.x, r.y, r.vx);
            refs.shift(i, s.dx, s.dy, e);
            reach_refs.shift(i, s.dx, s.dy, e_reach);
        }
    }
    return {!any_non_finite, spread, reach_spread};
}

DriftOutcome kickDriftWrap(simd::ParticleRecord* records, const Particles& forces,
                           const KickFactors& k, const LeesEdwardsBox& box,
                           const DisplacementReferences& refs,
                           const DisplacementReferences& reach_refs, bool pending_half_kick) {
    DriftOutcome all;
#pragma omp parallel
    {
        const parallel::Range mine = parallel::blockParticles(forces.size(), omp_get_thread_num(),
                                                              omp_get_num_threads(), simd::kLanes);
        const DriftOutcome part = driftRange(records, forces, k, box, refs, reach_refs,
                                             pending_half_kick, mine.begin, mine.end);
#pragma omp critical
        all = all.merged(part);
    }
    return all;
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
