// The pair kernel skips slots: those where no lane interacts (read, then cleared) and those too far
// at the build to have closed in since (not read at all). Neither may change a bit: a run that
// visits every slot (SimulationSettings::skip_unreachable_slots = false) must follow the plain run
// exactly, springs included; so must a run whose list is restored from its record every step.
// (The long runs, through many rebuilds: tests/integration/pair_kernel_test.cpp.)
#include "pair_kernel_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using demtest::expectSameState;
using demtest::ThreeRuns;

// Guards the spring reset of a pair that parts just as the list is rebuilt: a fast third disk
// forces a rebuild every step, so the collision of two disks ends on a build step, where the
// parted pair's slot must still be visited (and its spring cleared).
TEST(UnitPairKernel, PairPartingOnARebuildStepForgetsItsSpring) {
    const std::vector<demtest::Disk> disks = {
        {1.0, 4.0, 6.0, 0.5, 0.1}, {1.0, 6.0, 6.0, -0.5, -0.1}, {1.0, 2.0, 2.0, 5.0, 0.0}};
    const dem::ContactParameters law = demtest::contactParameters(1.0, 0.5, 0.5, 0.1, 0.0);
    const dem::LeesEdwardsBox box(12.0, 12.0, 0.0, 2.5e-2);
    ThreeRuns runs(demtest::makeParticles(disks), box, law);
    const dem::Simulation& plain = runs.plain;
    bool touched = false, parted = false;
    for (int step = 1; step <= 300; ++step) {
        runs.step(step);
        if (HasFatalFailure()) return;
        const bool touching = std::hypot(plain.particles().x[0] - plain.particles().x[1],
                                         plain.particles().y[0] - plain.particles().y[1]) < 1.0;
        touched = touched || touching;
        parted = parted || (touched && !touching);
    }
    EXPECT_TRUE(touched && parted) << "the collision did not happen";
    EXPECT_GT(plain.neighborList().buildCount(), 250) << "the list was not rebuilt every step";
    EXPECT_TRUE(plain.exportHistory().empty()) << "a parted pair kept its spring";
}

// Guards the large-system variant of the kernel (ForceField::kLargeSystemPositions: prefetches,
// and eta_n = m_red gamma_n computed per pair from the masses instead of read from the table the
// list build fills): the same bits as the in-cache variant, on a damped system whose masses all
// differ (so that another way of computing m_red would round differently), with and without
// attraction.
TEST(UnitPairKernel, LargeSystemVariantChangesNoBit) {
    for (const double attraction : {0.0, 0.02}) {
        SCOPED_TRACE(testing::Message() << "attraction " << attraction);
        double L = 0.0;
        dem::Particles start = demtest::denseLattice(14, L);
        std::mt19937_64 rng(5);
        std::uniform_real_distribution<double> factor(0.7, 1.3);
        for (double& m : start.mass)
            m *= factor(rng);
        const dem::ContactParameters law =
            demtest::contactParameters(1.0, 0.5, 0.5, 0.5, attraction);
        const dem::LeesEdwardsBox box(L, L, 0.05, 2.5e-2);
        dem::SimulationSettings large = demtest::settingsWithSkin(0.2);
        large.large_system_from = 0;
        ASSERT_LT(start.size(), dem::ForceField::kLargeSystemPositions);
        dem::Simulation in_cache(start, box, law, demtest::settingsWithSkin(0.2));
        dem::Simulation beyond(start, box, law, large);
        in_cache.setup(false);
        beyond.setup(false);
        for (int step = 1; step <= 300; ++step) {
            in_cache.step(false);
            beyond.step(false);
            expectSameState(in_cache, beyond, step);
            if (HasFatalFailure()) return;
        }
        EXPECT_GT(in_cache.exportHistory().size(), 50u) << "too few contacts to damp";
    }
}

// Guards the kernel's register stores of a block's forces (used while the storage is in kernel
// order, NeighborList::kernelOrderIsIdentity()): they must give the bits of the lane-by-lane
// stores through the kernel order, the last, partial block included, and a build must end them
// (its new order is not the storage's).
TEST(UnitPairKernel, ForcesStoredAsRegistersMatchTheLaneByLaneStores) {
    double L = 0.0;
    const dem::Particles start = demtest::denseLattice(14, L); // 196 disks: 12 blocks and 4 lanes
    ASSERT_NE(start.size() % dem::NeighborList::kLanes, 0u);
    const dem::ContactParameters law = demtest::contactParameters(1.0, 0.5, 0.5, 0.5, 0.02);
    const dem::LeesEdwardsBox box(L, L, 0.05, 2.5e-2);
    dem::ForceField ff(law, box.dt());
    dem::NeighborList list(ff.interactionRange(dem::maxRadius(start)), 0.2, ff.needsHistory(),
                           law.rangeFactor());
    std::vector<dem::simd::ParticleRecord> records;
    auto evaluate = [&](dem::Particles& p) {
        dem::gatherRecords(p, list, records);
        ff.compute(records, p, box, list, nullptr, false);
    };

    dem::Particles lanes = start; // storage in lattice order: the kernel order differs
    list.build(lanes, box);
    ASSERT_FALSE(list.kernelOrderIsIdentity());
    evaluate(lanes);

    const std::vector<std::uint32_t> old_of = list.renumberToKernelOrder();
    ASSERT_TRUE(list.kernelOrderIsIdentity());
    dem::Particles registers = start; // the storage renumbered as a Simulation renumbers it
    for (std::size_t k = 0; k < start.size(); ++k)
        dem::copyParticle(start, old_of[k], registers, k);
    evaluate(registers);
    dem::Particles lanes_renumbered = lanes;
    for (std::size_t k = 0; k < start.size(); ++k)
        dem::copyParticle(lanes, old_of[k], lanes_renumbered, k);
    EXPECT_EQ(demtest::firstDifference(registers, lanes_renumbered), "");
    EXPECT_GT(std::count_if(lanes.fx.begin(), lanes.fx.end(), [](double f) { return f != 0.0; }),
              150)
        << "too few disks with a force to compare";

    // A build orders the particles afresh: the lattice-order storage again, lane by lane.
    dem::Particles again = start;
    list.build(again, box);
    ASSERT_FALSE(list.kernelOrderIsIdentity());
    evaluate(again);
    EXPECT_EQ(demtest::firstDifference(again, lanes), "");
}

} // namespace
