// Simulation::advance runs the steps between samples inside one parallel region, each thread on
// its own share of the particles. It must be invisible: the same bits as one step() call per
// step, for any number of threads, through list builds (the team leaves the region for them),
// wraps across the sheared boundary, drag, and a caller's change between runs; and a non-finite
// state stops it with step()'s diagnosis.
#include "team_steps_support.hpp"

#include "libdem/engine/parallel/team.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <limits>
#include <string>

namespace {

using demtest::expectAdvanceMatchesSteps;
using demtest::Scene;
using demtest::shearedScene;

TEST(UnitTeamSteps, AdvanceGivesTheBitsOfOneStepPerCallOnOneThread) {
    expectAdvanceMatchesSteps(shearedScene(0.0), 1);
}

TEST(UnitTeamSteps, AdvanceGivesTheBitsOfOneStepPerCallOnTwoThreads) {
    expectAdvanceMatchesSteps(shearedScene(0.0), 2);
}

TEST(UnitTeamSteps, AdvanceAppliesDragAsStepDoes) {
    expectAdvanceMatchesSteps(shearedScene(0.3), 2);
}

// Guards that the split of the particles between threads changes no bit: a lopsided fixed split
// (one thread with a fifth of the blocks) against one thread.
TEST(UnitTeamSteps, AdvanceGivesTheSameBitsForAnySplitBetweenThreads) {
    Scene lopsided = shearedScene(0.0);
    lopsided.settings.thread_shares = {0.2, 0.8};
    const Scene plain = shearedScene(0.0);
    const int saved = omp_get_max_threads();
    omp_set_num_threads(1);
    dem::Simulation one(plain.start, plain.box, plain.law, plain.settings);
    one.setup(false);
    one.advance(300);
    omp_set_num_threads(2);
    dem::Simulation two(lopsided.start, lopsided.box, lopsided.law, lopsided.settings);
    two.setup(false);
    two.advance(300);
    omp_set_num_threads(saved);
    EXPECT_EQ(demtest::firstDifference(one.particles(), two.particles()), "");
    EXPECT_EQ(demtest::firstSpringDifference(one.exportHistory(), two.exportHistory()), "");
    EXPECT_GT(two.neighborList().buildCount(), 2);
}

// Guards the balance: shares move towards the faster thread, stay within the tolerance, and the
// ranges always cover every item once.
TEST(UnitTeamSteps, SharesFollowTheThreadsSpeeds) {
    dem::parallel::ThreadShares shares(2, {});
    EXPECT_EQ(shares.items(100, 0).end, 50u);
    EXPECT_FALSE(shares.rebalance({1.00, 1.02}, 100)) << "within the 3 % tolerance";
    // Thread 1 took twice as long for the same items: it is half as fast.
    ASSERT_TRUE(shares.rebalance({1.0, 2.0}, 100));
    const dem::parallel::Range a = shares.items(100, 0), b = shares.items(100, 1);
    EXPECT_EQ(a.begin, 0u);
    EXPECT_EQ(a.end, b.begin);
    EXPECT_EQ(b.end, 100u);
    // Halfway from 1/2 towards 2/3: 7/12 of the items.
    EXPECT_EQ(a.end, 58u);
    // Repeated, the split converges on the speeds (2 : 1) and stops moving.
    for (int k = 0; k < 20; ++k) {
        const double items0 = static_cast<double>(shares.items(100, 0).end);
        shares.rebalance({items0 / 2.0, (100.0 - items0) / 1.0}, 100);
    }
    EXPECT_NEAR(static_cast<double>(shares.items(100, 0).end), 66.7, 1.0);
    // A thread's zero time (nothing measured) changes nothing.
    EXPECT_FALSE(shares.rebalance({0.0, 1.0}, 100));
    // Fewer items than two per thread: nothing to balance.
    EXPECT_FALSE(shares.rebalance({1.0, 5.0}, 3));
    // However lopsided the times, no thread falls below a fifth of an equal share.
    dem::parallel::ThreadShares lopsided(2, {});
    for (int k = 0; k < 20; ++k)
        lopsided.rebalance({1e-9, 1.0}, 100);
    EXPECT_GE(lopsided.items(100, 1).end - lopsided.items(100, 1).begin, 9u);
}

// The split moves only for an imbalance that two windows in a row agree on: a blip in one window
// (a neighbour on the host for a moment) moves nothing.
TEST(UnitTeamSteps, OnlyALastingImbalanceMovesTheSplit) {
    dem::parallel::SustainedImbalance imbalance;
    EXPECT_TRUE(imbalance.confirm({1.0, 1.4}).empty()) << "a first window alone";
    EXPECT_TRUE(imbalance.confirm({1.0, 1.01}).empty()) << "the blip is gone";
    EXPECT_TRUE(imbalance.confirm({1.0, 1.4}).empty());
    EXPECT_TRUE(imbalance.confirm({1.3, 1.0}).empty()) << "the other thread slower: no agreement";
    const std::vector<double> both = imbalance.confirm({1.2, 1.0});
    ASSERT_EQ(both.size(), 2u) << "thread 0 slower twice in a row";
    EXPECT_DOUBLE_EQ(both[0], 2.5);
    EXPECT_DOUBLE_EQ(both[1], 2.0);
    EXPECT_TRUE(imbalance.confirm({1.2, 1.0}).empty()) << "a confirmation starts afresh";
    EXPECT_EQ(imbalance.confirm({1.2, 1.0}).size(), 2u);
    // Within the tolerance, or a thread that measured nothing: never an imbalance.
    EXPECT_TRUE(imbalance.confirm({1.0, 1.02}).empty());
    EXPECT_TRUE(imbalance.confirm({1.0, 1.02}).empty());
    EXPECT_TRUE(imbalance.confirm({0.0, 1.0}).empty());
    EXPECT_TRUE(imbalance.confirm({0.0, 1.0}).empty());
}

// Guards: a non-finite value met inside a run stops it with step()'s diagnosis.
TEST(UnitTeamSteps, NonFiniteStateStopsTheRunNamingTheParticle) {
    const Scene scene = shearedScene(0.0);
    dem::Simulation sim(scene.start, scene.box, scene.law, scene.settings);
    sim.setup(false);
    sim.advance(10);
    const std::int64_t id = sim.particles().id[42];
    sim.particles().vx[42] = std::numeric_limits<double>::infinity();
    try {
        sim.advance(10);
        FAIL() << "an infinite velocity passed";
    } catch (const dem::NumericalFailure& e) {
        EXPECT_NE(std::string(e.what()).find("particle id " + std::to_string(id) + " "),
                  std::string::npos)
            << e.what();
        EXPECT_NE(std::string(e.what()).find("step 11"), std::string::npos) << e.what();
    }
}

// Guards the split: every item in exactly one thread's range, in order, sizes within one.
TEST(UnitTeamSteps, StaticRangesCoverTheItemsOnce) {
    for (std::size_t count : {0, 1, 7, 16, 513})
        for (int team : {1, 2, 3, 8}) {
            std::size_t next = 0, smallest = count, largest = 0;
            for (int t = 0; t < team; ++t) {
                const dem::parallel::Range r = dem::parallel::staticRange(count, t, team);
                EXPECT_EQ(r.begin, next) << count << " items, thread " << t << " of " << team;
                next = r.end;
                smallest = std::min(smallest, r.end - r.begin);
                largest = std::max(largest, r.end - r.begin);
            }
            EXPECT_EQ(next, count) << count << " items over " << team;
            EXPECT_LE(largest - smallest, 1u) << count << " items over " << team;
        }
    // Particles by blocks of 16: whole blocks, the last one partial.
    const dem::parallel::Range a = dem::parallel::blockParticles(300, 0, 2, 16);
    const dem::parallel::Range b = dem::parallel::blockParticles(300, 1, 2, 16);
    EXPECT_EQ(a.begin, 0u);
    EXPECT_EQ(a.end, 160u);
    EXPECT_EQ(b.begin, 160u);
    EXPECT_EQ(b.end, 300u);
}

} // namespace
