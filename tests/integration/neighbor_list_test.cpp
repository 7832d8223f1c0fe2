// Verlet list on a sheared (Lees-Edwards) box, at length: the exact pair set against brute force
// over many boxes, offsets and seeds, and no interacting pair missed while a shear flow carries
// disks through thousands of steps and wraps (the short cases: tests/unit/neighbor_list_test.cpp).
#include "neighbor_list_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace {

using namespace demtest::neighbor;

// Guards the cell-list build against brute force: sheared boxes, offsets near 0 and near Lx,
// zero and non-zero origins, rectangular boxes, and the all-pairs path of a small box.
TEST(IntegrationNeighborList, MatchesBruteForceOnShearedBoxes) {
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
TEST(IntegrationNeighborList, NoInteractingPairIsMissedWhileAShearFlowCarriesDisksThroughWraps) {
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
TEST(IntegrationNeighborList, NoInteractingPairIsMissedWhenTheReachIsRefreshed) {
    const auto [builds, refreshes] = followShearFlowThroughWraps(7);
    EXPECT_GT(builds, 10);
    EXPECT_GT(refreshes, 400);
}

// Guards lists whose skin changes from one build to the next (SkinPolicy, here adapting to a
// short target lifetime, so that every list is thinner than the cells, which keep the first
// skin's size), with the reach refreshed between: no interacting pair is missed.
TEST(IntegrationNeighborList, NoInteractingPairIsMissedWhenEachListHasAnotherSkin) {
    dem::SkinPolicy skins;
    skins.largest = kSkin;
    skins.adaptive = true;
    skins.target_lifetime = 15;
    const auto [builds, refreshes] = followShearFlowThroughWraps(7, &skins);
    // Lists of kSkin live about 120 steps here; the thinnest skin (a sixth of it) about 20.
    EXPECT_GT(builds, 3000 / 40) << "the skins should have thinned";
    EXPECT_GT(refreshes, 400);
}

} // namespace
