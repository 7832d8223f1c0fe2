#pragma once
// The pair kernel: neighbour traversal, Lees-Edwards separation, force/torque accumulation and
// (only on sample steps) the per-particle virial, for one block of simd::kLanes particles at a
// time (one particle per lane) walking their slot-major neighbour rows together. Effects are
// compile-time policies; the instantiation is chosen once at set-up by ForceField.
//
// The list is full (each pair from both sides) and every pair evaluation is exactly antisymmetric
// (evaluating (j, i) gives the exact negation of (i, j)'s force and spring, and the same torque
// factor), so momentum is conserved to the last bit. Each particle sums its own force in its row
// order and writes no one else's: no scatter, no atomics, and bitwise independence of the thread
// count.
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/contact/contact_law.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/observe/virial_sample.hpp"
#include "libdem/engine/simd/lane_separation.hpp"
#include "libdem/engine/simd/lanes.hpp"

namespace dem::contact {

template <class Cohesion, class Damping, class Friction> struct ContactLaw {
    LinearRepulsion normal;
    Cohesion cohesion;
    Damping damping;
    Friction friction;
};

/// Per-lane virial sums of a block.
struct VirialLanes : VirialSums<VecD, VecD> {
    VirialAccumulator lane(int l) const {
        VirialAccumulator a;
        for (int k = 0; k < kVirialPartCount; ++k) {
            a.xx[k] = xx[k][l];
            a.yy[k] = yy[k][l];
            a.xy[k] = xy[k][l];
            a.yx[k] = yx[k][l];
        }
        a.contacts = static_cast<int>(contacts[l]);
        return a;
    }
};

/// Blocks ahead of the one being evaluated whose data the kernel asks the memory for: their list
/// entries, damping coefficients and springs (kTableAhead), and the records their reachable slots
/// name (kRecordsAhead; its entries were asked for kTableAhead - kRecordsAhead blocks before).
/// The records are asked for nearer than the entries because their indices are read from those
/// entries, which must have arrived by then. Other distances did no better; in cache the
/// prefetches cost time, so ForceField asks for them only from ForceField::kLargeSystemPositions
/// on (journal: docs/notes/2026-12-code-comment-figures.md).
inline constexpr std::size_t kTableAhead = 4, kRecordsAhead = 2;

/// What block b asks the memory for (see above): the list entries of block b + kTableAhead, with
/// their damping coefficients (EtaTable) and springs (Springs), and the records named by the
/// reachable slots of block b + kRecordsAhead. Changes no result.
template <bool EtaTable, bool Springs>
[[gnu::always_inline]] inline void
prefetchBlocksAhead(const NeighborList& list, const simd::ParticleRecord* rec, const double* eta_n,
                    const double* hist_x, const double* hist_y, std::size_t b,
                    std::size_t block_end, double approach) {
    constexpr int W = simd::kLanes;
    const std::uint32_t* nbr = list.slotNeighbors();
    // The neighbours' records are where a large system waits: most lie close to the block along
    // the curve, but the rest are spread too irregularly for the hardware to predict.
    if (b + kTableAhead < block_end) {
        const std::size_t ahead = list.blockStart(b + kTableAhead);
        for (std::uint32_t s = 0; s < list.blockSlots(b + kTableAhead); ++s) {
            const std::size_t e = ahead + std::size_t{s} * W;
            __builtin_prefetch(nbr + e);
            if constexpr (EtaTable) {
                __builtin_prefetch(eta_n + e);
                __builtin_prefetch(eta_n + e + W / 2);
            }
            if constexpr (Springs) {
                __builtin_prefetch(hist_x + e, 1);
                __builtin_prefetch(hist_x + e + W / 2, 1);
                __builtin_prefetch(hist_y + e, 1);
                __builtin_prefetch(hist_y + e + W / 2, 1);
            }
        }
    }
    if (b + kRecordsAhead < block_end) {
        const std::size_t ahead = list.blockStart(b + kRecordsAhead);
        const std::uint32_t reach = list.reachableSlots(b + kRecordsAhead, approach);
        for (std::uint32_t s = 0; s < reach; ++s)
            for (int l = 0; l < W; ++l)
                __builtin_prefetch(rec + nbr[ahead + std::size_t{s} * W + l]);
    }
}

/// Forces and torques on every particle from the list, written into p.fx, p.fy, p.torque (by
/// storage index). `rec` holds the particles in kernel order (NeighborList::kernelOrder()),
/// `eta_n` the damping coefficient m_red gamma_n of every list entry (read only with damping
/// whose policy does not compute it from the masses).
/// Sheared: the box has a non-zero offset or shear rate (otherwise the image terms are skipped).
/// The blocks [block_begin, block_end) only (a thread's share); `approach`: the list's approach
/// bound, for the slots that may be skipped. `prefetch`: ask for the data of the blocks ahead (a
/// large system; changes no result).
template <class Cohesion, class Damping, class Friction, bool Sheared, bool Sample,
          bool UpdateHistory>
void computeBlockForces(const ContactLaw<Cohesion, Damping, Friction>& law,
                        const simd::ParticleRecord* rec, const double* eta_n,
                        const LeesEdwardsBox& box, NeighborList& list, Particles& p,
                        ParticleVirials* sample, std::size_t block_begin, std::size_t block_end,
                        double approach, bool prefetch) {
    using simd::select;
    using simd::zeroUnless;
    constexpr int W = simd::kLanes;
    const std::size_t n = p.size();
    const std::uint32_t* __restrict nbr = list.slotNeighbors();
    const double* __restrict lengths = list.rowLengths();
    const std::uint32_t* __restrict order = list.kernelOrder().data();
    double* __restrict hist_x = Friction::hasHistory ? list.history().sx.data() : nullptr;
    double* __restrict hist_y = Friction::hasHistory ? list.history().sy.data() : nullptr;
    const LaneSeparation images(box);
    // Storage in kernel order (a Simulation renumbers it at every build): a whole block's forces
    // go out as three register stores. Lane by lane through the order, the compiler spills the
    // sums and runs a scalar loop beside the slots' vector work. The same bits either way.
    const bool identity_order = list.kernelOrderIsIdentity();
    [[maybe_unused]] EntryForceColumns entry_forces;
    if constexpr (Sample) entry_forces = sample->entryForces();

    for (std::size_t b = block_begin; b < block_end; ++b) {
        std::uint32_t own[W];
        for (int l = 0; l < W; ++l)
            own[l] = static_cast<std::uint32_t>(b * W + l);
        const simd::RecordLanes I = simd::loadTransposed(rec, own);
        const VecD row_length = simd::load(lengths + b * W);
        VecD fx{}, fy{}, tq{};
        [[maybe_unused]] VirialLanes acc;

        if (prefetch) {
            constexpr bool eta_table = Damping::enabled && !Damping::etaFromMasses;
            prefetchBlocksAhead<eta_table, Friction::hasHistory>(list, rec, eta_n, hist_x, hist_y,
                                                                 b, block_end, approach);
        }
        const std::uint32_t slots = list.reachableSlots(b, approach);
        const std::size_t first = list.blockStart(b); // once: the stores below may alias the list
        for (std::uint32_t s = 0; s < slots; ++s) {
            const std::size_t e = first + std::size_t{s} * W;
            const simd::RecordLanes J = simd::loadTransposed(rec, nbr + e);
            VecD dy = I.y - J.y;
            VecD dx = I.x - J.x;
            [[maybe_unused]] VecD image_vx{};
            const bool crosses_y = images.apply<Sheared>(dx, dy, image_vx);

            const VecD rsq = dx * dx + dy * dy;
            const VecD radsum = I.radius + J.radius;
            const Mask valid = static_cast<double>(s) < row_length;
            const Mask contact = valid & (rsq < radsum * radsum);
            [[maybe_unused]] Mask shell{};
            [[maybe_unused]] VecD lc{};
            Mask active = contact;
            if constexpr (Cohesion::enabled) {
                lc = law.cohesion.cutoff(radsum);
                active = valid & (rsq < lc * lc);
                shell = active & ~contact;
            }
            if (!simd::any(active)) {
                // Nothing touches: the pairs that just separated forget their springs. Most
                // such slots hold zeros already and are left unwritten, so that their lines stay
                // clean and are never written back to memory.
                if constexpr (Friction::hasHistory) {
                    if (simd::anyBitSet(simd::load(hist_x + e), simd::load(hist_y + e))) {
                        simd::store(hist_x + e, VecD{});
                        simd::store(hist_y + e, VecD{});
                    }
                }
                continue;
            }
            // Idle lanes get r = 1 so that no lane divides by zero.
            const VecD rsq_safe = select(active, rsq, simd::broadcast(1.0));
            const VecD r = simd::sqrt(rsq_safe);
            const VecD rinv = 1.0 / r;
            const VecD rsqinv = 1.0 / rsq_safe;

            // Overlapping pairs: elastic repulsion, normal damping, friction. The image's extra
            // vx is subtracted last so that the (j, i) evaluation is the exact negation.
            VecD vr1 = I.vx - J.vx;
            if constexpr (Sheared)
                if (crosses_y) vr1 = vr1 - image_vx; // v - 0 is v, -0 included
            const VecD vr2 = I.vy - J.vy;
            const VecD vnnr = vr1 * dx + vr2 * dy;
            // With attraction the shell lanes take the same path, with eq. (fc)'s force alone:
            // their damping and friction are masked off (masked operations cost no more).
            VecD elastic;
            if constexpr (Cohesion::enabled)
                elastic = law.cohesion.forceOverR(radsum, r, rinv, lc);
            else
                elastic = law.normal.forceOverR(radsum, r, rinv);
            [[maybe_unused]] VecD damp{};
            if constexpr (Damping::enabled) {
                VecD eta;
                if constexpr (Damping::etaFromMasses)
                    eta = law.damping.etaN(I.mass, J.mass, law.damping.gamma_n);
                else
                    eta = simd::load(eta_n + e);
                damp = law.damping.dampOverR(eta, vnnr, rsqinv);
            }
            VecD ccel = elastic;
            if constexpr (Damping::enabled && Cohesion::enabled)
                ccel = select(contact, elastic - damp, elastic);
            else if constexpr (Damping::enabled)
                ccel = elastic - damp;
            VecD fcx = dx * ccel, fcy = dy * ccel;
            [[maybe_unused]] VecD fs1{}, fs2{};
            if constexpr (Friction::hasHistory) {
                const VecD vn1 = dx * vnnr * rsqinv;
                const VecD vn2 = dy * vnnr * rsqinv;
                const VecD vt1 = vr1 - vn1;
                const VecD vt2 = vr2 - vn2;
                const VecD wr3 = (I.radius_omega + J.radius_omega) * rinv;
                const VecD vtr1 = vt1 + dy * wr3;
                const VecD vtr2 = vt2 - dx * wr3;
                VecD sx = simd::load(hist_x + e), sy = simd::load(hist_y + e);
                law.friction.template apply<UpdateHistory>(dx, dy, r, rsqinv, vtr1, vtr2, ccel, sx,
                                                           sy, fs1, fs2);
                simd::store(hist_x + e, zeroUnless(contact, sx));
                simd::store(hist_y + e, zeroUnless(contact, sy));
                const VecD tor3 = rinv * (dx * fs2 - dy * fs1);
                tq -= zeroUnless(contact, I.radius * tor3);
                if constexpr (Cohesion::enabled) {
                    fcx = select(contact, fcx + fs1, fcx);
                    fcy = select(contact, fcy + fs2, fcy);
                } else {
                    fcx = fcx + fs1;
                    fcy = fcy + fs2;
                }
            }
            fx += zeroUnless(active, fcx);
            fy += zeroUnless(active, fcy);

            if constexpr (Sample) {
                acc.add(VirialPart::Repulsive, dx, dy, zeroUnless(contact, dx * elastic),
                        zeroUnless(contact, dy * elastic));
                if constexpr (Cohesion::enabled)
                    acc.add(VirialPart::Attractive, dx, dy, zeroUnless(shell, dx * elastic),
                            zeroUnless(shell, dy * elastic));
                if constexpr (Damping::enabled)
                    acc.add(VirialPart::Dissipative, dx, dy, zeroUnless(contact, -(dx * damp)),
                            zeroUnless(contact, -(dy * damp)));
                if constexpr (Friction::hasHistory)
                    acc.add(VirialPart::Tangential, dx, dy, zeroUnless(contact, fs1),
                            zeroUnless(contact, fs2));
                acc.contacts += zeroUnless(contact, simd::broadcast(1.0));
                if (entry_forces.interacting) {
                    // As FramePair has them: F_c = (F_c / r) r, F_d = -(F_d / r) r.
                    simd::store(entry_forces.conservative + e, zeroUnless(active, elastic * r));
                    [[maybe_unused]] VecD fd{};
                    if constexpr (Damping::enabled) fd = zeroUnless(contact, -(damp * r));
                    simd::store(entry_forces.dissipative + e, fd);
                    simd::store(entry_forces.tangential_x + e, zeroUnless(contact, fs1));
                    simd::store(entry_forces.tangential_y + e, zeroUnless(contact, fs2));
                    simd::store(entry_forces.interacting + e,
                                zeroUnless(active, simd::broadcast(1.0)));
                }
            }
        }
        if (!Sample && identity_order && (b + 1) * W <= n) {
            simd::store(p.fx.data() + b * W, fx);
            simd::store(p.fy.data() + b * W, fy);
            simd::store(p.torque.data() + b * W, tq);
            continue;
        }
        for (int l = 0; l < W; ++l) {
            const std::size_t k = b * W + l;
            if (k >= n) break;
            const std::uint32_t i = order[k];
            p.fx[i] = fx[l];
            p.fy[i] = fy[l];
            p.torque[i] = tq[l];
            if constexpr (Sample) sample->store(i, acc.lane(l));
        }
    }
}

} // namespace dem::contact
