#include "libdem/engine/observe/measure.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace dem {
namespace {

int sign(double v) {
    return (v > 0.0) - (v < 0.0);
}

} // namespace

Observables measure(const Particles& p, const LeesEdwardsBox& box, const NeighborList& list,
                    const ParticleVirials& virials, const FlowProfile& profile,
                    const std::uint32_t* visit) {
    auto at = [visit](std::size_t m) -> std::size_t { return visit ? visit[m] : m; };
    const std::size_t n = p.size();
    const double inv_area = 1.0 / box.area();
    Observables o;
    o.strain = box.strain();

    // Virial parts: the full list counts each pair twice.
    // The sums run in local variables, which nothing else can alias: kept in registers, not
    // stored and reloaded per particle (the same additions in the same order).
    std::size_t contacts = 0;
    double sum_xx[kVirialPartCount] = {}, sum_yy[kVirialPartCount] = {};
    double sum_xy[kVirialPartCount] = {}, sum_yx[kVirialPartCount] = {};
    for (std::size_t m = 0; m < n; ++m) {
        const VirialAccumulator& a = virials[at(m)];
        for (int k = 0; k < kVirialPartCount; ++k) {
            sum_xx[k] += a.xx[k];
            sum_yy[k] += a.yy[k];
            sum_xy[k] += a.xy[k];
            sum_yx[k] += a.yx[k];
        }
        contacts += static_cast<std::size_t>(a.contacts);
    }
    for (int k = 0; k < kVirialPartCount; ++k) {
        o.part[k].xx = sum_xx[k];
        o.part[k].yy = sum_yy[k];
        o.part[k].xy = sum_xy[k];
        o.part[k].yx = sum_yx[k];
    }
    for (auto& s : o.part) {
        s.xx *= -0.5 * inv_area;
        s.yy *= -0.5 * inv_area;
        s.xy *= -0.5 * inv_area;
        s.yx *= -0.5 * inv_area;
    }

    // The kinetic stress about the local mean flow V_x(y), the energies, the spin and torque sums.
    completeSample(o, particleSums(p, box.ylo(), box.ly(), box.area(), profile.bins, visit), n,
                   static_cast<double>(contacts), box.shearRate());

    // C_tau and the largest overlap: one more pass over the contacts, only on sample steps, in
    // parallel and in any order: the sign sum is an integer and the largest overlap a maximum,
    // with ties broken by the pair's ids, so the result is the same for every thread count.
    struct Overlaps {
        long long sign_sum = 0;
        double max_overlap = 0.0;
        double max_fraction = 0.0;
        std::int64_t id_i = -1, id_j = -1;
        void take(double overlap, double fraction, std::int64_t i, std::int64_t j) {
            max_overlap = std::max(max_overlap, overlap);
            if (fraction > max_fraction || (fraction == max_fraction && id_i >= 0 &&
                                            std::pair(i, j) < std::pair(id_i, id_j))) {
                max_fraction = fraction;
                id_i = i;
                id_j = j;
            }
        }
        void merge(const Overlaps& o) {
            sign_sum += o.sign_sum;
            max_overlap = std::max(max_overlap, o.max_overlap);
            if (o.id_i >= 0) take(o.max_overlap, o.max_fraction, o.id_i, o.id_j);
        }
    };
    Overlaps all;
#pragma omp parallel
    {
        Overlaps mine;
#pragma omp for schedule(static) nowait
        for (std::size_t i = 0; i < n; ++i) {
            // Slots beyond the reachable ones hold no interacting pair, let alone a contact.
            const NeighborList::Row row = list.interactingRow(i);
            const int sign_i = sign(p.torque[i]);
            for (std::uint32_t s_ = 0; s_ < row.count; ++s_) {
                const std::uint32_t j = list.neighbor(row.entry(s_));
                const Separation s = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
                const double rsq = s.dx * s.dx + s.dy * s.dy;
                const double radsum = p.radius[i] + p.radius[j];
                const bool touching = rsq < radsum * radsum;
                mine.sign_sum += touching ? sign_i * sign(p.torque[j]) : 0; // no branch
                // The square root and division only for a contact that may reach (or tie) the
                // largest overlap or fraction so far: r <= max(d - overlap, d (1 - fraction)),
                // widened far beyond rounding, so that no pair that take() would keep is left
                // out (the bits do not change; a sampled step with every contact through take()
                // spent a quarter of its time here).
                const double reach =
                    std::max(radsum - mine.max_overlap, radsum * (1.0 - mine.max_fraction)) *
                    (1.0 + 1e-9);
                if (touching & (rsq <= reach * reach)) {
                    const double overlap = radsum - std::sqrt(rsq);
                    mine.take(overlap, overlap / radsum, p.id[i], p.id[j]);
                }
            }
        }
#pragma omp critical
        all.merge(mine);
    }
    const long long sign_sum = all.sign_sum;
    const double max_overlap = all.max_overlap;
    if (all.id_i >= 0 && all.max_fraction > 0.0) {
        o.max_overlap_fraction = all.max_fraction;
        o.max_overlap_id_i = all.id_i;
        o.max_overlap_id_j = all.id_j;
    }
    o.torque_sign_correlation = contacts > 0
                                    ? static_cast<double>(sign_sum) / static_cast<double>(contacts)
                                    : std::numeric_limits<double>::quiet_NaN();
    o.max_overlap = max_overlap;
    return o;
}

std::vector<double> particlePressure(const Particles& p, const ParticleVirials& virials) {
    std::vector<double> out(p.size());
    constexpr int rep = static_cast<int>(VirialPart::Repulsive);
    constexpr int att = static_cast<int>(VirialPart::Attractive);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const VirialAccumulator& a = virials[i];
        const double d = 2.0 * p.radius[i];
        const double trace = (a.xx[rep] + a.yy[rep]) + (a.xx[att] + a.yy[att]);
        out[i] = trace / (std::numbers::pi * d * d);
    }
    return out;
}

std::vector<FramePair> sampledPairs(const Particles& p, const NeighborList& list,
                                    const ParticleVirials& virials) {
    if (!virials.recordsEntryForces())
        throw std::logic_error("sampledPairs: the sample recorded no entry forces");
    const std::vector<double>& interacting = virials.interacting();
    if (interacting.size() != list.tableSize())
        throw std::logic_error("sampledPairs: the sample is not of the present list");
    std::vector<FramePair> out;
    for (std::size_t i = 0; i < list.particleCount(); ++i) {
        const NeighborList::Row r = list.row(i);
        for (std::uint32_t s = 0; s < r.count; ++s) {
            const std::uint32_t e = r.entry(s);
            if (interacting[e] == 0.0) continue;
            const std::uint32_t j = list.neighbor(e);
            if (p.id[j] <= p.id[i]) continue; // the (j, i) entry is the exact negation
            out.push_back({p.id[i], p.id[j], virials.conservative()[e], virials.dissipative()[e],
                           virials.tangentialX()[e], virials.tangentialY()[e]});
        }
    }
    std::sort(out.begin(), out.end(), [](const FramePair& a, const FramePair& b) {
        return a.id_i != b.id_i ? a.id_i < b.id_i : a.id_j < b.id_j;
    });
    return out;
}

} // namespace dem
