// Verlet list on a sheared (Lees-Edwards) box: exact pair set against brute force, row order (by
// separation beyond the pair's range), symmetry, the rebuild criterion, and the tangential history
// carried over rebuilds.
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

namespace {

constexpr double kAttraction = 0.05;
constexpr double kMaxRange = (1.0 + 2.0 * kAttraction) * 1.4; // l_c of two large disks
constexpr double kSkin = 0.3;

struct BoxSpec {
    double lx, ly, xlo, ylo;
};

/// N disks (half d = 1, half d = 1.4) uniform in the box, a fifth of them pressed against the
/// four edges (including exactly on xlo / ylo and one ulp below the upper edges).
dem::Particles randomParticles(int n, const BoxSpec& b, std::uint64_t seed) {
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
double minimumImageDistance(const dem::LeesEdwardsBox& box, const dem::Particles& p, std::size_t i,
                            std::size_t j) {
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
std::vector<std::vector<std::uint32_t>> bruteForceRows(const dem::LeesEdwardsBox& box,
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
std::vector<std::uint32_t> rowInListOrder(const dem::NeighborList& list, std::size_t i) {
    std::vector<std::uint32_t> out;
    const dem::NeighborList::Row r = list.row(i);
    for (std::uint32_t s = 0; s < r.count; ++s)
        out.push_back(list.neighbor(r.entry(s)));
    return out;
}

/// Particle i's row as a set (ascending storage index).
std::vector<std::uint32_t> rowOf(const dem::NeighborList& list, std::size_t i) {
    std::vector<std::uint32_t> out = rowInListOrder(list, i);
    std::sort(out.begin(), out.end());
    return out;
}

/// Asserts the list is exactly the brute-force set without duplicates, symmetric, and each row
/// sorted closest first (relative to the pair's interaction range) with ties by id.
void expectExactList(const dem::NeighborList& list, const dem::LeesEdwardsBox& box,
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

// Guards the cell-list build against brute force: sheared boxes, offsets near 0 and near Lx,
// zero and non-zero origins, rectangular boxes, and the all-pairs path of a small box.
// Guards the cell order's curve: every cell of the grid once, each step to an adjacent cell, the
// first half in x < side / 2.
TEST(UnitNeighborList, HilbertCurveVisitsEveryCellOnceInUnitSteps) {
    for (std::uint32_t side : {1u, 2u, 4u, 16u}) {
        std::vector<int> x_of(side * side, -1), y_of(side * side, -1);
        for (std::uint32_t y = 0; y < side; ++y)
            for (std::uint32_t x = 0; x < side; ++x) {
                const std::uint64_t d = dem::hilbertIndex(side, x, y);
                ASSERT_LT(d, std::uint64_t{side} * side) << "side " << side;
                ASSERT_EQ(x_of[d], -1) << "two cells at position " << d << ", side " << side;
                x_of[d] = static_cast<int>(x);
                y_of[d] = static_cast<int>(y);
                if (side > 1) {
                    EXPECT_EQ(d < side * side / 2, x < side / 2) << x << ", " << y;
                }
            }
        for (std::size_t d = 1; d < x_of.size(); ++d)
            EXPECT_EQ(std::abs(x_of[d] - x_of[d - 1]) + std::abs(y_of[d] - y_of[d - 1]), 1)
                << "step " << d << " of side " << side;
    }
}

TEST(UnitNeighborList, MatchesBruteForceOnShearedBoxes) {
    const std::vector<BoxSpec> boxes = {
        {23.7, 19.3, 0.0, 0.0},    // 12 x 10 cells
        {21.1, 24.6, -3.7, 5.2},   // non-zero origin
        {5.62, 5.8, 101.3, -47.9}, // 3 x 3 cells: the smallest stencil
        {5.0, 4.5, 0.0, 0.0},      // fewer than 3 cells: all pairs
    };
    int configurations = 0;
    for (const BoxSpec& b : boxes) {
        const int n = b.lx * b.ly > 100.0 ? 400 : 30;
        const std::vector<double> offsets = {0.0,        1e-13,      0.37 * b.lx,
                                             0.5 * b.lx, b.lx - 0.2, b.lx - 1e-12};
        for (const double offset : offsets) {
            for (const std::uint64_t seed : {1u, 2u, 3u}) {
                SCOPED_TRACE(testing::Message()
                             << "box " << b.lx << " x " << b.ly << " at (" << b.xlo << ", " << b.ylo
                             << "), offset " << offset << ", seed " << seed);
                dem::LeesEdwardsBox box(b.lx, b.ly, 0.01, 1e-3);
                box.setOrigin(b.xlo, b.ylo);
                box.setReference(0, offset, 0.0);
                ASSERT_EQ(box.offset(), offset);
                const dem::Particles p = randomParticles(n, b, seed);
                dem::NeighborList list(kMaxRange, kSkin, false);
                list.build(p, box);
                expectExactList(list, box, p);
                // Per-pair ranges (1 + 2a)(r_i + r_j) + skin, as the simulation builds it.
                const double factor = 1.0 + 2.0 * kAttraction;
                dem::NeighborList per_pair(kMaxRange, kSkin, false, factor);
                per_pair.build(p, box);
                expectExactList(per_pair, box, p, factor);
                EXPECT_LT(per_pair.entryCount(), list.entryCount());
                ++configurations;
            }
        }
    }
    EXPECT_EQ(configurations, 4 * 6 * 3);
}

// Guards the rebuild criterion on the sheared-frame displacements dU (sheared_displacement.hpp):
// pairs close in by at most the spread of dU, so one particle may move by almost the skin, two in
// opposite directions by half of it each; a drift of the whole system does not count, nor does a
// flow that follows the shear, but particles at rest in a shearing box move by -e y in that frame.
TEST(UnitNeighborList, NeedsRebuildWhenTheShearedFrameDisplacementsSpreadBeyondTheSkin) {
    const BoxSpec b{23.7, 19.3, 0.0, 0.0};
    const double rate = 0.01, dt = 1e-3;
    dem::LeesEdwardsBox box(b.lx, b.ly, rate, dt);
    dem::Particles p = randomParticles(300, b, 5);
    const dem::Particles at_build = p;
    dem::NeighborList list(kMaxRange, kSkin, false);
    EXPECT_TRUE(list.needsRebuild(p, box)) << "an unbuilt list is never valid";
    list.build(p, box);
    EXPECT_FALSE(list.needsRebuild(p, box));

    auto move = [&](std::size_t i, double distance, double sign) {
        p.x[i] = at_build.x[i] + sign * distance * 0.6;
        p.y[i] = at_build.y[i] - sign * distance * 0.8;
    };
    move(17, 0.95 * kSkin, 1.0);
    EXPECT_FALSE(list.needsRebuild(p, box)) << "one particle moved by 0.95 skin";
    move(17, 1.05 * kSkin, 1.0);
    EXPECT_TRUE(list.needsRebuild(p, box)) << "one particle moved by 1.05 skin";
    move(17, 0.45 * kSkin, 1.0);
    move(18, 0.45 * kSkin, -1.0);
    EXPECT_FALSE(list.needsRebuild(p, box)) << "two moved apart by 0.45 skin each";
    move(18, 0.6 * kSkin, -1.0);
    EXPECT_TRUE(list.needsRebuild(p, box)) << "two moved apart by 0.45 and 0.6 skin";
    p = at_build;
    for (std::size_t i = 0; i < p.size(); ++i) { // the whole system, by 10 skins (no wrap)
        p.x[i] += 10.0 * kSkin;
        p.y[i] += 0.5 * kSkin;
    }
    EXPECT_FALSE(list.needsRebuild(p, box)) << "a drift of everyone closes in no pair";
    p = at_build;

    // Particles at rest while the image row slides by rate Ly dt per step: in the sheared frame
    // they move by -e y, which spreads over e times the height they span (about Ly).
    double y_min = p.y[0], y_max = p.y[0];
    for (double y : p.y) {
        y_min = std::min(y_min, y);
        y_max = std::max(y_max, y);
    }
    const double span = (y_max - y_min) / b.ly, slide_per_step = rate * b.ly * dt;
    box.setStep(static_cast<std::int64_t>(0.9 * kSkin / slide_per_step));
    EXPECT_FALSE(list.needsRebuild(p, box));
    box.setStep(static_cast<std::int64_t>(1.1 * kSkin / (span * slide_per_step)));
    EXPECT_TRUE(list.needsRebuild(p, box));
    // The same strain, 1.1 skins of slide, with everyone carried by the shear (x += e y): no
    // pair has closed in by more than e times its listing range.
    const double e = box.strain();
    ASSERT_GT(e * b.ly, kSkin);
    ASSERT_LT(e * list.listRange(), 0.5 * kSkin);
    for (std::size_t i = 0; i < p.size(); ++i)
        p.x[i] = at_build.x[i] + e * (at_build.y[i] - b.ylo); // unwrapped, as the references
    EXPECT_FALSE(list.needsRebuild(p, box)) << "an affine flow needs no rebuild";
    // ... and the list built there is exact.
    for (std::size_t i = 0; i < p.size(); ++i)
        if (p.x[i] >= b.xlo + b.lx) p.x[i] -= b.lx;
    list.build(p, box);
    EXPECT_FALSE(list.needsRebuild(p, box));
    expectExactList(list, box, p);
}

/// Pairs (i < j) closer than `range` in some Lees-Edwards image, independently of the list's
/// code: each of the three image rows, the x distance folded into [-Lx/2, Lx/2].
std::vector<std::pair<std::size_t, std::size_t>>
pairsWithin(const dem::LeesEdwardsBox& box, const dem::Particles& p, double range) {
    std::vector<std::pair<std::size_t, std::size_t>> out;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j)
            for (int ky = -1; ky <= 1; ++ky) {
                const double dy = p.y[i] - p.y[j] - ky * box.ly();
                if (std::abs(dy) >= range) continue;
                double dx = p.x[i] - p.x[j] - ky * box.offset();
                dx -= box.lx() * std::nearbyint(dx / box.lx());
                if (dx * dx + dy * dy < range * range) {
                    out.emplace_back(i, j);
                    break;
                }
            }
    return out;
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

/// Disks in a shear flow plus non-affine motion, carried through many wraps across every boundary
/// by the drift pass; the list is rebuilt only when advance() asks, and its reach refreshed every
/// `refresh_every` steps (0: never), each new list's skin chosen by `skins` (none: kSkin). At every
/// step every pair within its interaction range must be in the list, in a slot the kernel reads
/// (interactingRow), by brute force. Returns the list builds and the reach refreshes.
std::pair<int, int> followShearFlowThroughWraps(int refresh_every,
                                                const dem::SkinPolicy* skins = nullptr) {
    const BoxSpec b{23.7, 19.3, -1.3, 2.1};
    const double rate = 0.05, dt = 0.01;
    dem::LeesEdwardsBox box(b.lx, b.ly, rate, dt);
    box.setOrigin(b.xlo, b.ylo);
    dem::Particles p = randomParticles(300, b, 17);
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> noise(-1.0, 1.0);
    const double y_mid = b.ylo + 0.5 * b.ly;
    FreeFlight flight(p, dt, [&](std::size_t i) {
        const double vy = 0.08 * noise(rng);
        return std::pair{rate * (p.y[i] - y_mid) + 0.01 * noise(rng), vy};
    });
    dem::NeighborList list(kMaxRange, kSkin, false);
    list.build(p, box);
    const double interaction = list.listRange() - kSkin;
    int builds = 1, refreshes = 0, y_wraps = 0, checked_pairs = 0;
    const int steps = 3000;
    std::vector<dem::simd::ParticleRecord> kernel_records;
    for (int step = 1; step <= steps; ++step) {
        const dem::DriftOutcome drift = flight.step(box, step, list, p, y_wraps);
        EXPECT_TRUE(drift.finite);
        if (list.advance(drift.spread, drift.reach_spread, box)) {
            list.build(p, box, skins ? skins->next(list.skin(), step - list.buildStep()) : kSkin);
            ++builds;
        }
        for (const auto& [i, j] : pairsWithin(box, p, interaction)) {
            const dem::NeighborList::Row row = list.interactingRow(i);
            bool found = false;
            for (std::uint32_t s = 0; s < row.count && !found; ++s)
                found = list.neighbor(row.entry(s)) == j;
            if (!found) {
                ADD_FAILURE() << "step " << step << ": pair (" << i << ", " << j
                              << ") interacts but is not where the kernel reads";
                return {builds, refreshes};
            }
            ++checked_pairs;
        }
        if (refresh_every > 0 && step % refresh_every == 0) {
            // The list is not renumbered here: the refresh maps kernel positions to storage.
            dem::gatherRecords(p, list, kernel_records);
            list.refreshReach(kernel_records.data(), box, 0, list.blockCount(), list.approach());
            list.recordReach(0.0, box.strain());
            ++refreshes;
        }
    }
    EXPECT_GT(y_wraps, 40);
    EXPECT_GT(checked_pairs, 100 * steps);
    return {builds, refreshes};
}

// Guards the skin criterion in motion (followShearFlowThroughWraps). The list lives as long as
// the non-affine motion allows: on raw displacements the top and bottom rows, 2 rate Ly/2 apart,
// and the image slide would force a rebuild about every 16 steps here.
TEST(UnitNeighborList, NoInteractingPairIsMissedWhileAShearFlowCarriesDisksThroughWraps) {
    const auto [builds, refreshes] = followShearFlowThroughWraps(0);
    const int steps = 3000;
    // The non-affine spread (vx noise 0.02 wide, vy 0.16) and the strain term allow about 120
    // steps per list; raw displacements about 16.
    EXPECT_LT(builds, steps / 60) << "builds";
    EXPECT_GT(builds, steps / 300) << "builds";
}

// Guards the reach refresh (NeighborList::refreshReach): with the slot gaps measured again every
// 7 steps and the reach counted from there (through wraps, and with list builds in between),
// still no interacting pair lies outside the slots the kernel reads.
TEST(UnitNeighborList, NoInteractingPairIsMissedWhenTheReachIsRefreshed) {
    const auto [builds, refreshes] = followShearFlowThroughWraps(7);
    EXPECT_GT(builds, 10);
    EXPECT_GT(refreshes, 400);
}

// Guards lists whose skin changes from one build to the next (SkinPolicy, here adapting to a
// short target lifetime, so that every list is thinner than the cells, which keep the first
// skin's size), with the reach refreshed between: no interacting pair is missed.
TEST(UnitNeighborList, NoInteractingPairIsMissedWhenEachListHasAnotherSkin) {
    dem::SkinPolicy skins;
    skins.largest = kSkin;
    skins.adaptive = true;
    skins.target_lifetime = 15;
    const auto [builds, refreshes] = followShearFlowThroughWraps(7, &skins);
    // Lists of kSkin live about 120 steps here; the thinnest skin (a sixth of it) about 20.
    EXPECT_GT(builds, 3000 / 40) << "the skins should have thinned";
    EXPECT_GT(refreshes, 400);
}

// Guards the references' shift at a wrap (dx - e dy in the sheared frame): disks carried by the
// shear and drifting upwards together cross the top and the x boundaries, and their sheared-frame
// displacements stay together to round-off at every step (a raw shift would move a wrapped one
// by e Ly). Only the strain term |e| l_list then ends a list.
TEST(UnitNeighborList, AFlowThatFollowsTheShearKeepsTheShearedFrameDisplacementsTogether) {
    const BoxSpec b{23.7, 19.3, -1.3, 2.1};
    const double rate = 0.05, dt = 0.01, rise = 0.05;
    dem::LeesEdwardsBox box(b.lx, b.ly, rate, dt);
    box.setOrigin(b.xlo, b.ylo);
    dem::Particles p = randomParticles(300, b, 23);
    const double y_mid = b.ylo + 0.5 * b.ly;
    FreeFlight flight(p, dt, [&](std::size_t i) {
        return std::pair{rate * (p.y[i] - y_mid), rise};
    });
    dem::NeighborList list(kMaxRange, kSkin, false);
    list.build(p, box);
    int builds = 1, y_wraps = 0;
    const int steps = 3000;
    for (int step = 1; step <= steps; ++step) {
        const dem::DriftOutcome drift = flight.step(box, step, list, p, y_wraps);
        ASSERT_LT(drift.spread.diameter(), 1e-9) << "step " << step;
        if (list.advance(drift.spread, drift.reach_spread, box)) {
            list.build(p, box);
            ++builds;
        }
    }
    EXPECT_GT(y_wraps, 20);
    const double steps_per_list = kSkin / (rate * dt * list.listRange());
    EXPECT_NEAR(builds, 1.0 + steps / std::ceil(steps_per_list), 1.0);
}

// Guards the history merge: springs of pairs present before and after a rebuild are carried over
// to their new slots, new pairs start from zero.
TEST(UnitNeighborList, RebuildCarriesHistoryOfSurvivingPairs) {
    const BoxSpec b{21.1, 24.6, -3.7, 5.2};
    dem::LeesEdwardsBox box(b.lx, b.ly, 0.02, 1e-3);
    box.setOrigin(b.xlo, b.ylo);
    box.setStep(4321);
    dem::Particles p = randomParticles(400, b, 9);
    dem::NeighborList list(kMaxRange, kSkin, true);
    list.build(p, box);
    ASSERT_GE(list.history().sx.size(), list.entryCount());

    // Tag every slot with a value unique to its (i, j).
    auto tag = [](std::size_t i, std::uint32_t j) {
        return 1.0 + static_cast<double>(i) * 1000.0 + j;
    };
    std::map<std::pair<std::size_t, std::uint32_t>, double> before;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t s = 0; s < list.row(i).count; ++s) {
            const std::uint32_t e = list.row(i).entry(s);
            list.history().sx[e] = tag(i, list.neighbor(e));
            list.history().sy[e] = -tag(i, list.neighbor(e));
            before[{i, list.neighbor(e)}] = tag(i, list.neighbor(e));
        }

    // Move everyone by up to 0.4 (staying in the box) and shear on: some pairs leave, some join.
    std::mt19937_64 rng(99);
    std::uniform_real_distribution<double> u(-0.4, 0.4);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.x[i] = std::clamp(p.x[i] + u(rng), b.xlo, std::nextafter(b.xlo + b.lx, b.xlo));
        p.y[i] = std::clamp(p.y[i] + u(rng), b.ylo, std::nextafter(b.ylo + b.ly, b.ylo));
    }
    box.setStep(9876);
    list.build(p, box);
    expectExactList(list, box, p);
    ASSERT_GE(list.history().sx.size(), list.entryCount());

    int kept = 0, fresh = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::uint32_t s = 0; s < list.row(i).count; ++s) {
            const std::uint32_t e = list.row(i).entry(s);
            const auto it = before.find({i, list.neighbor(e)});
            if (it != before.end()) {
                ASSERT_EQ(list.history().sx[e], it->second);
                ASSERT_EQ(list.history().sy[e], -it->second);
                ++kept;
            } else {
                ASSERT_EQ(list.history().sx[e], 0.0);
                ASSERT_EQ(list.history().sy[e], 0.0);
                ++fresh;
            }
        }
    EXPECT_GT(kept, 100);
    EXPECT_GT(fresh, 10);
}

} // namespace
