#pragma once
// The one pair loop: neighbour traversal, Lees-Edwards separation, force/torque accumulation and
// (only on sample steps) the per-particle virial. Effects are compile-time policies; the
// instantiation is chosen once at set-up by ForceField.
//
// The list is full (each pair from both sides) and every pair evaluation is exactly antisymmetric,
// so each particle sums its own force in canonical neighbour order, writes no one else's memory,
// and the result is bitwise independent of the thread count.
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

template <class Cohesion, class Damping, class Friction, bool Sample, bool UpdateHistory>
void computePairForces(const ContactLaw<Cohesion, Damping, Friction>& law, Particles& p,
                       const LeesEdwardsBox& box, NeighborList& list, ParticleVirials* sample) {
    const std::size_t n = p.size();
    const double* __restrict x = p.x.data();
    const double* __restrict y = p.y.data();
    const double* __restrict vx = p.vx.data();
    const double* __restrict vy = p.vy.data();
    const double* __restrict w = p.omega.data();
    const double* __restrict rad = p.radius.data();
    const double* __restrict mass = p.mass.data();
    double* __restrict fx_out = p.fx.data();
    double* __restrict fy_out = p.fy.data();
    double* __restrict tq_out = p.torque.data();
    double* hist_x = nullptr;
    double* hist_y = nullptr;
    if constexpr (Friction::hasHistory) {
        hist_x = list.history().sx.data();
        hist_y = list.history().sy.data();
    }
    const std::uint32_t* __restrict row = list.rowStarts().data();
    const std::uint32_t* __restrict nbr = list.neighbors().data();

#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
        const double xi = x[i], yi = y[i], vxi = vx[i], vyi = vy[i], wi = w[i];
        const double radi = rad[i], mi = mass[i];
        double fxi = 0.0, fyi = 0.0, tqi = 0.0;
        VirialAccumulator acc;
        for (std::uint32_t slot = row[i]; slot < row[i + 1]; ++slot) {
            const std::uint32_t j = nbr[slot];
            const Separation s = box.separation(xi, yi, x[j], y[j]);
            const double dx = s.dx, dy = s.dy;
            const double rsq = dx * dx + dy * dy;
            const double radsum = radi + rad[j];

            if (rsq >= radsum * radsum) {
                if constexpr (Friction::hasHistory) {
                    hist_x[slot] = 0.0;
                    hist_y[slot] = 0.0;
                }
                if constexpr (Cohesion::enabled) {
                    const double lc = law.cohesion.cutoff(radsum);
                    if (rsq < lc * lc) {
                        const double r = std::sqrt(rsq);
                        const double ccel = law.cohesion.shellForce(radsum, r) / r;
                        fxi += dx * ccel;
                        fyi += dy * ccel;
                        if constexpr (Sample)
                            acc.add(VirialPart::Attractive, dx, dy, dx * ccel, dy * ccel);
                    }
                }
                continue;
            }

            // Overlapping pair: elastic repulsion, normal damping, friction.
            const double r = std::sqrt(rsq);
            const double rinv = 1.0 / r;
            const double rsqinv = 1.0 / rsq;
            // Relative velocity to the image of j; the image's extra vx is subtracted last so that
            // the (j, i) evaluation is the exact negation of (i, j).
            const double vr1 = (vxi - vx[j]) - s.image_vx;
            const double vr2 = vyi - vy[j];
            const double vnnr = vr1 * dx + vr2 * dy;
            const double elastic = law.normal.forceOverR(radsum, r, rinv);
            double damp = 0.0;
            if constexpr (Damping::enabled) {
                const double mj = mass[j];
                const double m_red = mi * mj / (mi + mj);
                damp = law.damping.dampOverR(m_red, vnnr, rsqinv);
            }
            const double ccel = elastic - damp;
            double fs1 = 0.0, fs2 = 0.0;
            if constexpr (Friction::hasHistory) {
                const double vn1 = dx * vnnr * rsqinv;
                const double vn2 = dy * vnnr * rsqinv;
                const double vt1 = vr1 - vn1;
                const double vt2 = vr2 - vn2;
                const double wr3 = (radi * wi + rad[j] * w[j]) * rinv;
                const double vtr1 = vt1 + dy * wr3;
                const double vtr2 = vt2 - dx * wr3;
                law.friction.template apply<UpdateHistory>(dx, dy, r, rsqinv, vtr1, vtr2, ccel,
                                                           hist_x[slot], hist_y[slot], fs1, fs2);
                const double tor3 = rinv * (dx * fs2 - dy * fs1);
                tqi -= radi * tor3;
            }
            fxi += dx * ccel + fs1;
            fyi += dy * ccel + fs2;
            if constexpr (Sample) {
                acc.add(VirialPart::Repulsive, dx, dy, dx * elastic, dy * elastic);
                if constexpr (Damping::enabled)
                    acc.add(VirialPart::Dissipative, dx, dy, -(dx * damp), -(dy * damp));
                if constexpr (Friction::hasHistory)
                    acc.add(VirialPart::Tangential, dx, dy, fs1, fs2);
                ++acc.contacts;
            }
        }
        fx_out[i] = fxi;
        fy_out[i] = fyi;
        tq_out[i] = tqi;
        if constexpr (Sample) sample->store(i, acc);
    }
}

} // namespace dem::contact
