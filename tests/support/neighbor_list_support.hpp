#pragma once
// The scenes and the brute-force checks that tests/unit/neighbor_list_test.cpp and
// tests/integration/neighbor_list_test.cpp share: random disks pressed against a box's edges,
// the exact list by brute force, and disks in free flight driven by the drift pass alone.
#include "dem_test_support.hpp"

#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/contact/force_field.hpp"
#include "libdem/engine/integrate/velocity_verlet.hpp"
#include "libdem/engine/neighbor/hilbert_curve.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/neighbor/skin_policy.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace demtest::neighbor {

inline constexpr double kAttraction = 0.05;
inline constexpr double kMaxRange = (1.0 + 2.0 * kAttraction) * 1.4; // l_c of two large disks
inline constexpr double kSkin = 0.3;

struct BoxSpec {
    double lx, ly, xlo, ylo;
};

/// N disks (half d = 1, half d = 1.4) uniform in the box, a fifth of them pressed against the
/// four edges (including exactly on xlo / ylo and one ulp below the upper edges).
inline dem::Particles randomParticles(int n, const BoxSpec& b, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    dem::Particles p;
    p.resize(static_cast<std::size_t>(n));
    const double xhi = b.xlo + b.lx, yhi = b.ylo + b.ly;
    for (int i = 0; i < n; ++i) {
        const double d = i < n / 2 ? 1.0 : 1.4;
        p.id[i] = i + 1;
        p.radius[i] = 0.5 * d;
        p.mass[i] = d * d;
        double x = b.xlo + u(rng) * b.lx;
        double y = b.ylo + u(rng) * b.ly;
        switch (i % 20) {
        case 0:
            y = b.ylo + 0.3 * u(rng);
            break;
        case 1:
            y = yhi - 0.3 * u(rng);
            break;
        case 2:
            x = b.xlo + 0.3 * u(rng);
            break;
        case 3:
            x = xhi - 0.3 * u(rng);
            break;
        case 4:
            x = b.xlo;
            y = std::nextafter(yhi, b.ylo);
            break;
        case 5:
            x = std::nextafter(xhi, b.xlo);
            y = b.ylo;
            break;
        default:
            break;
        }
        if (x >= xhi) x = std::nextafter(xhi, b.xlo);
        if (y >= yhi) y = std::nextafter(yhi, b.ylo);
        p.x[i] = x;
        p.y[i] = y;
    }
    return p;
}

/// Independent distance: minimum over the Lees-Edwards images of j (3 rows, 7 columns).
inline double minimumImageDistance(const dem::LeesEdwardsBox& box, const dem::Particles& p,
                                   std::size_t i, std::size_t j) {
    double best = std::numeric_limits<double>::infinity();
    for (int ky = -1; ky <= 1; ++ky)
        for (int kx = -3; kx <= 3; ++kx) {
            const double dx = p.x[i] - (p.x[j] + ky * box.offset() + kx * box.lx());
            const double dy = p.y[i] - (p.y[j] + ky * box.ly());
            best = std::min(best, std::sqrt(dx * dx + dy * dy));
        }
    return best;
}

/// Rows within `range` of each particle, or (range_factor > 0) within the pair's own range
/// range_factor (r_i + r_j) + kSkin.
inline std::vector<std::vector<std::uint32_t>> bruteForceRows(const dem::LeesEdwardsBox& box,
                                                              const dem::Particles& p, double range,
                                                              double range_factor) {
    std::vector<std::vector<std::uint32_t>> rows(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = 0; j < p.size(); ++j)
            if (j != i &&
                minimumImageDistance(box, p, i, j) <
                    (range_factor > 0.0 ? range_factor * (p.radius[i] + p.radius[j]) + kSkin
                                        : range))
                rows[i].push_back(static_cast<std::uint32_t>(j));
    return rows;
}

/// Particle i's row in list order (closest first).
inline std::vector<std::uint32_t> rowInListOrder(const dem::NeighborList& list, std::size_t i) {
    std::vector<std::uint32_t> out;
    const dem::NeighborList::Row r = list.row(i);
    for (std::uint32_t s = 0; s < r.count; ++s)
        out.push_back(list.neighbor(r.entry(s)));
    return out;
}

/// Particle i's row as a set (ascending storage index).
inline std::vector<std::uint32_t> rowOf(const dem::NeighborList& list, std::size_t i) {
    std::vector<std::uint32_t> out = rowInListOrder(list, i);
    std::sort(out.begin(), out.end());
    return out;
}

/// Asserts the list is exactly the brute-force set without duplicates, symmetric, and each row
/// sorted closest first (relative to the pair's interaction range) with ties by id.
inline void expectExactList(const dem::NeighborList& list, const dem::LeesEdwardsBox& box,
                            const dem::Particles& p, double range_factor = 0.0) {
    ASSERT_EQ(list.particleCount(), p.size());
    const auto expected = bruteForceRows(box, p, list.listRange(), range_factor);
    std::size_t total = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const std::vector<std::uint32_t> row = rowOf(list, i);
        ASSERT_EQ(row, expected[i])
            << "row of particle " << i << " at (" << p.x[i] << ", " << p.y[i] << ")";
        ASSERT_TRUE(std::adjacent_find(row.begin(), row.end(), std::greater_equal<>()) == row.end())
            << "row " << i << " holds a neighbour twice";
        const std::vector<std::uint32_t> listed = rowInListOrder(list, i);
        // Closest first relative to the pair's interaction range: r - l_ij non-decreasing.
        auto relative = [&](std::uint32_t j) {
            const double range = range_factor > 0.0 ? range_factor * (p.radius[i] + p.radius[j])
                                                    : list.listRange() - kSkin;
            return minimumImageDistance(box, p, i, j) - range;
        };
        for (std::size_t s = 1; s < listed.size(); ++s) {
            const double before = relative(listed[s - 1]);
            const double here = relative(listed[s]);
            // The brute-force distance may differ from the list's in the last bit.
            ASSERT_LE(before, here + 1e-12) << "row " << i << " not closest first at slot " << s;
        }
        for (std::uint32_t j : row) {
            const std::vector<std::uint32_t> back = rowOf(list, j);
            ASSERT_TRUE(std::binary_search(back.begin(), back.end(), static_cast<std::uint32_t>(i)))
                << "pair (" << i << ", " << j << ") listed one way only";
        }
        total += row.size();
    }
    EXPECT_EQ(list.entryCount(), total);
    EXPECT_GT(total, 0u);
    // Each block's span: the lowest and highest kernel position its entries and lanes name.
    constexpr std::uint32_t W = dem::NeighborList::kLanes;
    for (std::size_t b = 0; b < list.blockCount(); ++b) {
        std::uint32_t lowest = static_cast<std::uint32_t>(b) * W, highest = lowest + W - 1;
        for (std::uint32_t e = list.blockStart(b); e < list.blockStart(b) + list.blockSlots(b) * W;
             ++e) {
            lowest = std::min(lowest, list.slotNeighbors()[e]);
            highest = std::max(highest, list.slotNeighbors()[e]);
        }
        ASSERT_EQ(list.blockNeighborSpan(b).lowest, lowest) << "block " << b;
        ASSERT_EQ(list.blockNeighborSpan(b).highest, highest) << "block " << b;
    }
}

/// Disks that move on at constant velocities (no forces), for driving the drift pass alone: the
/// kernel's records of `p` (by storage index) with the velocities `velocity(i)` gives.
struct FreeFlight {
    std::vector<dem::simd::ParticleRecord> records;
    dem::Particles no_forces;
    dem::KickFactors kicks;

    template <class Velocity>
    FreeFlight(const dem::Particles& p, double dt, Velocity velocity)
        : records(p.size()), no_forces(p), kicks(dem::kickFactors(p, dt)) {
        for (std::size_t i = 0; i < p.size(); ++i) {
            const auto [vx, vy] = velocity(i);
            records[i] = {p.x[i], p.y[i], 0.0, vy, vx, p.radius[i], p.mass[i], 0.0};
        }
        no_forces.fx.assign(p.size(), 0.0);
        no_forces.fy.assign(p.size(), 0.0);
        no_forces.torque.assign(p.size(), 0.0);
    }
    /// One drift pass (step `step` of `box`) from the references of `list`; copies the positions
    /// into `p` and counts the particles that wrapped across y.
    dem::DriftOutcome step(dem::LeesEdwardsBox& box, int step, dem::NeighborList& list,
                           dem::Particles& p, int& y_wraps) {
        box.setStep(step);
        const dem::DriftOutcome drift =
            dem::driftRange(records.data(), no_forces, kicks, box, list.references(),
                            list.reachReferences(), false, 0, p.size());
        for (std::size_t i = 0; i < p.size(); ++i) {
            if (std::abs(records[i].y - p.y[i]) > 0.5 * box.ly()) ++y_wraps;
            p.x[i] = records[i].x;
            p.y[i] = records[i].y;
        }
        return drift;
    }
};

} // namespace demtest::neighbor
