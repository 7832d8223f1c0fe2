// Verlet list on a sheared (Lees-Edwards) box: exact pair set against brute force, row order (by
// separation beyond the pair's range), symmetry, the rebuild criterion, and the tangential history
// carried over rebuilds.
// (The brute force over many boxes and the long flows through wraps:
// tests/integration/neighbor_list_test.cpp.)
#include "neighbor_list_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace {

using namespace demtest::neighbor;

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
