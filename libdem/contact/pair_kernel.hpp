#pragma once
// The pair loops: neighbour traversal, Lees-Edwards separation, force/torque accumulation and
// (only on sample steps) the per-particle virial. Effects are compile-time policies; the
// instantiation is chosen once at set-up by ForceField.
//
// The list is full (each pair from both sides) and every pair evaluation is exactly antisymmetric
// (evaluating (j, i) gives the exact negation of (i, j)'s force and spring, and the same torque
// factor). Each particle sums its own force in canonical neighbour order and writes no one else's
// row, so the result is bitwise independent of the thread count and of when the list was built.
// Two loops share one pair evaluator and give the same bits:
//  - computePairForces evaluates every pair from both sides and fills the virials (sample steps);
//  - computePairForcesOnce evaluates each pair once, from its lower index, writes the result and
//    its exact negation into both rows' slots, and then sums each row in order (all other steps:
//    half the arithmetic).
#include "libdem/box/lees_edwards_box.hpp"
#include "libdem/contact/contact_law.hpp"
#include "libdem/neighbor/neighbor_list.hpp"
#include "libdem/observe/virial_sample.hpp"
#include "libdem/state/particles.hpp"

#include <cmath>

namespace dem::contact {

template <class Cohesion, class Damping, class Friction> struct ContactLaw {
    LinearRepulsion normal;
    Cohesion cohesion;
    Damping damping;
    Friction friction;
};

/// One pair (i, j) seen from i: the force on i, the torque factor tor3 (torque on i is
/// -r_i tor3, on j -r_j tor3) and the parts the virial split needs.
struct PairOutcome {
    bool contact = false; ///< r < d_ij
    bool shell = false;   ///< d_ij <= r < l_c (attraction only)
    double fx = 0.0, fy = 0.0;
    double tor3 = 0.0;
    double elastic = 0.0, damp = 0.0; ///< contact: kn (d_ij - r) / r and eta_n v_n . r / r^2
    double fs1 = 0.0, fs2 = 0.0;      ///< contact: tangential force
};

/// Evaluates one pair and advances (or resets) its spring (sx, sy) in place.
template <class Cohesion, class Damping, class Friction, bool UpdateHistory>
inline PairOutcome evaluatePair(const ContactLaw<Cohesion, Damping, Friction>& law,
                                const Separation& s, double radi, double radj, double vxi,
                                double vyi, double wi, double vxj, double vyj, double wj, double mi,
                                double mj, double* sx, double* sy) {
    PairOutcome o;
    const double dx = s.dx, dy = s.dy;
    const double rsq = dx * dx + dy * dy;
    const double radsum = radi + radj;
    if (rsq >= radsum * radsum) {
        if constexpr (Friction::hasHistory) {
            *sx = 0.0;
            *sy = 0.0;
        }
        if constexpr (Cohesion::enabled) {
            const double lc = law.cohesion.cutoff(radsum);
            if (rsq < lc * lc) {
                const double r = std::sqrt(rsq);
                const double ccel = law.cohesion.shellForce(radsum, r) / r;
                o.shell = true;
                o.fx = dx * ccel;
                o.fy = dy * ccel;
            }
        }
        return o;
    }
    // Overlapping pair: elastic repulsion, normal damping, friction.
    const double r = std::sqrt(rsq);
    const double rinv = 1.0 / r;
    const double rsqinv = 1.0 / rsq;
    // Relative velocity to the image of j; the image's extra vx is subtracted last so that the
    // (j, i) evaluation is the exact negation of (i, j).
    const double vr1 = (vxi - vxj) - s.image_vx;
    const double vr2 = vyi - vyj;
    const double vnnr = vr1 * dx + vr2 * dy;
    o.contact = true;
    o.elastic = law.normal.forceOverR(radsum, r, rinv);
    if constexpr (Damping::enabled) {
        const double m_red = mi * mj / (mi + mj);
        o.damp = law.damping.dampOverR(m_red, vnnr, rsqinv);
    }
    const double ccel = o.elastic - o.damp;
    if constexpr (Friction::hasHistory) {
        const double vn1 = dx * vnnr * rsqinv;
        const double vn2 = dy * vnnr * rsqinv;
        const double vt1 = vr1 - vn1;
        const double vt2 = vr2 - vn2;
        const double wr3 = (radi * wi + radj * wj) * rinv;
        const double vtr1 = vt1 + dy * wr3;
        const double vtr2 = vt2 - dx * wr3;
        law.friction.template apply<UpdateHistory>(dx, dy, r, rsqinv, vtr1, vtr2, ccel, *sx, *sy,
                                                   o.fs1, o.fs2);
        o.tor3 = rinv * (dx * o.fs2 - dy * o.fs1);
    }
    o.fx = dx * ccel + o.fs1;
    o.fy = dy * ccel + o.fs2;
    return o;
}

/// What both pair loops read: particle arrays, the list, and the springs (null without friction;
/// evaluatePair touches them only when the law has history).
template <class Friction> struct PairInputs {
    const double *x, *y, *vx, *vy, *w, *rad, *mass;
    const std::uint32_t *row, *nbr;
    double* hist_x = nullptr;
    double* hist_y = nullptr;

    PairInputs(const Particles& p, NeighborList& list)
        : x(p.x.data()), y(p.y.data()), vx(p.vx.data()), vy(p.vy.data()), w(p.omega.data()),
          rad(p.radius.data()), mass(p.mass.data()), row(list.rowStarts().data()),
          nbr(list.neighbors().data()) {
        if constexpr (Friction::hasHistory) {
            hist_x = list.history().sx.data();
            hist_y = list.history().sy.data();
        }
    }
    double* springX(std::uint32_t slot) const {
        return Friction::hasHistory ? hist_x + slot : nullptr;
    }
    double* springY(std::uint32_t slot) const {
        return Friction::hasHistory ? hist_y + slot : nullptr;
    }
};

template <class Cohesion, class Damping, class Friction, bool Sample, bool UpdateHistory>
void computePairForces(const ContactLaw<Cohesion, Damping, Friction>& law, Particles& p,
                       const LeesEdwardsBox& box, NeighborList& list, ParticleVirials* sample) {
    const PairInputs<Friction> in(p, list);
    const std::size_t n = p.size();
    const double* __restrict x = in.x;
    const double* __restrict y = in.y;
    const double* __restrict vx = in.vx;
    const double* __restrict vy = in.vy;
    const double* __restrict w = in.w;
    const double* __restrict rad = in.rad;
    const double* __restrict mass = in.mass;
    const std::uint32_t* __restrict row = in.row;
    const std::uint32_t* __restrict nbr = in.nbr;
    double* __restrict fx_out = p.fx.data();
    double* __restrict fy_out = p.fy.data();
    double* __restrict tq_out = p.torque.data();

#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], wi = w[i];
        const double radi = rad[i], mi = mass[i];
        double fxi = 0.0, fyi = 0.0, tqi = 0.0;
        VirialAccumulator acc;
        for (std::uint32_t slot = row[i]; slot < row[i + 1]; ++slot) {
            const std::uint32_t j = nbr[slot];
            const Separation s = box.separation(xi, yi, x[j], y[j]);
            const PairOutcome o = evaluatePair<Cohesion, Damping, Friction, UpdateHistory>(
                law, s, radi, rad[j], vxi, vyi, wi, vx[j], vy[j], w[j], mi, mass[j],
                in.springX(slot), in.springY(slot));
            if (o.shell) {
                fxi += o.fx;
                fyi += o.fy;
                if constexpr (Sample) acc.add(VirialPart::Attractive, s.dx, s.dy, o.fx, o.fy);
            } else if (o.contact) {
                if constexpr (Friction::hasHistory) tqi -= radi * o.tor3;
                fxi += o.fx;
                fyi += o.fy;
                if constexpr (Sample) {
                    acc.add(VirialPart::Repulsive, s.dx, s.dy, s.dx * o.elastic, s.dy * o.elastic);
                    if constexpr (Damping::enabled)
                        acc.add(VirialPart::Dissipative, s.dx, s.dy, -(s.dx * o.damp),
                                -(s.dy * o.damp));
                    if constexpr (Friction::hasHistory)
                        acc.add(VirialPart::Tangential, s.dx, s.dy, o.fs1, o.fs2);
                    ++acc.contacts;
                }
            }
        }
        fx_out[i] = fxi;
        fy_out[i] = fyi;
        tq_out[i] = tqi;
        if constexpr (Sample) sample->store(i, acc);
    }
}

template <class Cohesion, class Damping, class Friction, bool UpdateHistory>
void computePairForcesOnce(const ContactLaw<Cohesion, Damping, Friction>& law, Particles& p,
                           const LeesEdwardsBox& box, NeighborList& list) {
    const PairInputs<Friction> in(p, list);
    const std::size_t n = p.size();
    const double* __restrict x = in.x;
    const double* __restrict y = in.y;
    const double* __restrict vx = in.vx;
    const double* __restrict vy = in.vy;
    const double* __restrict w = in.w;
    const double* __restrict rad = in.rad;
    const double* __restrict mass = in.mass;
    const std::uint32_t* __restrict row = in.row;
    const std::uint32_t* __restrict nbr = in.nbr;
    const std::uint32_t* __restrict partner = list.partners().data();
    NeighborList::PairResults& out = list.pairResults();
    double* __restrict out_fx = out.fx.data();
    double* __restrict out_fy = out.fy.data();
    double* __restrict out_tq = out.torque.data();

    // Each slot is written by exactly one pair evaluation (the lower index's), so threads never
    // share a slot; the sums below start only when every slot is written. Contiguous halves per
    // thread: with ids in spatial order (as the preparation numbers them) each particle owns about
    // half its pairs and the writes into other rows stay near the seam.
#pragma omp parallel
    {
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], wi = w[i];
            const double radi = rad[i], mi = mass[i];
            for (std::uint32_t slot = row[i]; slot < row[i + 1]; ++slot) {
                const std::uint32_t j = nbr[slot];
                if (j < i) continue;
                const Separation s = box.separation(xi, yi, x[j], y[j]);
                double* sx = in.springX(slot);
                double* sy = in.springY(slot);
                const PairOutcome o = evaluatePair<Cohesion, Damping, Friction, UpdateHistory>(
                    law, s, radi, rad[j], vxi, vyi, wi, vx[j], vy[j], w[j], mi, mass[j], sx, sy);
                const std::uint32_t back = partner[slot];
                if constexpr (Friction::hasHistory) {
                    *in.springX(back) = o.contact ? -*sx : 0.0;
                    *in.springY(back) = o.contact ? -*sy : 0.0;
                }
                out_fx[slot] = o.fx;
                out_fy[slot] = o.fy;
                out_fx[back] = -o.fx;
                out_fy[back] = -o.fy;
                const bool torque = Friction::hasHistory && o.contact;
                out_tq[slot] = torque ? radi * o.tor3 : 0.0;
                out_tq[back] = torque ? rad[j] * o.tor3 : 0.0;
            }
        }
#pragma omp for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            double fxi = 0.0, fyi = 0.0, tqi = 0.0;
            for (std::uint32_t slot = row[i]; slot < row[i + 1]; ++slot) {
                fxi += out_fx[slot];
                fyi += out_fy[slot];
                tqi -= out_tq[slot];
            }
            p.fx[i] = fxi;
            p.fy[i] = fyi;
            p.torque[i] = tqi;
        }
    }
}

} // namespace dem::contact
