// Simulation::advance against one step() per step on the team layouts that take longer: three
// threads on two cores and a system large enough for the kernel's large-system variant; and
// the team's barrier, round after round (the other layouts: tests/unit/team_steps_test.cpp).
#include "team_steps_support.hpp"

#include "libdem/engine/parallel/team.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <atomic>

namespace {

using demtest::expectAdvanceMatchesSteps;
using demtest::Scene;
using demtest::shearedScene;

// Three threads on two cores: a thread imports from two owners and exports to two readers, and
// the middle thread has a seam on each side (RecordHalo's multi-owner bookkeeping).
TEST(IntegrationTeamSteps, AdvanceGivesTheBitsOfOneStepPerCallOnThreeThreads) {
    expectAdvanceMatchesSteps(shearedScene(0.0), 3);
}

// A system large enough for the kernel's large-system variant (ForceField::kLargeSystemPositions:
// it prefetches the blocks ahead, and computes eta_n from the masses), with the team's halo
// redirecting the entries the prefetch reads.
TEST(IntegrationTeamSteps, AdvanceGivesTheBitsOfOneStepPerCallOnALargeSystem) {
    Scene large;
    double length = 0.0;
    large.start = demtest::denseLattice(314, length);
    ASSERT_GE(large.start.size(), dem::ForceField::kLargeSystemPositions);
    large.box = dem::LeesEdwardsBox(length, length, 0.05, 2.5e-3);
    large.law = demtest::contactParameters(1.0, 0.5, 0.5, 0.5, 0.02);
    large.settings = demtest::settingsWithSkin(0.2);
    expectAdvanceMatchesSteps(large, 2);
}

// Guards the barrier: what each thread wrote before arriving is what all read after it, round
// after round (more threads than cores, so that waiters also go to sleep).
TEST(IntegrationTeamSteps, BarrierPublishesEveryThreadsWrites) {
    constexpr int kThreads = 4, kRounds = 2000;
    dem::parallel::TeamBarrier barrier(kThreads);
    std::atomic<int> wrong{0};
    int written[kThreads] = {};
#pragma omp parallel num_threads(kThreads)
    {
        const int t = omp_get_thread_num();
#pragma omp single
        barrier.setSize(omp_get_num_threads());
        for (int round = 1; round <= kRounds; ++round) {
            written[t] = round; // a plain write: the barrier must order it
            barrier.arriveAndWait(t);
            for (int u = 0; u < barrier.size(); ++u)
                if (written[u] != round) wrong.fetch_add(1, std::memory_order_relaxed);
            barrier.arriveAndWait(t); // nobody writes the next round before all have read
        }
    }
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_EQ(barrier.size(), kThreads);
}

} // namespace
