// The pair kernel skips slots: those where no lane interacts (read, then cleared) and those too far
// at the build to have closed in since (not read at all). Neither may change a bit: a run that
// visits every slot (SimulationSettings::skip_unreachable_slots = false) must follow the plain run
// exactly, springs included; so must a run whose list is restored from its record every step.
// Here the long runs, through many rebuilds and contacts that form and break (the short cases:
// tests/unit/pair_kernel_test.cpp).
#include "pair_kernel_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace {

using demtest::expectSameState;
using demtest::ThreeRuns;

// Guards: slot skipping (by interaction and by the approach bound) changes no bit, through list
// rebuilds and contacts that form and break.
TEST(IntegrationPairKernel, SkippedSlotsChangeNoBit) {
    for (const double attraction : {0.0, 0.02}) {
        SCOPED_TRACE(testing::Message() << "attraction " << attraction);
        double L = 0.0;
        const dem::Particles start = demtest::denseLattice(14, L);
        const dem::ContactParameters law =
            demtest::contactParameters(1.0, 0.5, 0.5, 0.5, attraction);
        const dem::LeesEdwardsBox box(L, L, 0.05, 2.5e-2);
        ThreeRuns runs(start, box, law);
        const dem::Simulation& plain = runs.plain;
        const std::int64_t builds_before = plain.neighborList().buildCount();
        int contacts_broken = 0;
        std::size_t previous_contacts = plain.exportHistory().size();
        for (int step = 1; step <= 400; ++step) {
            runs.step(step);
            if (HasFatalFailure()) return;
            const std::size_t contacts = plain.exportHistory().size();
            contacts_broken += contacts < previous_contacts;
            previous_contacts = contacts;
        }
        EXPECT_GT(plain.neighborList().buildCount() - builds_before, 3) << "too few rebuilds";
        EXPECT_GT(contacts_broken, 10) << "too few contacts broke to exercise the spring reset";
    }
}

// Guards the reach refresh inside team runs (Simulation::advance re-measures the slot gaps once
// the reach bound has grown, NeighborList::refreshReach): runs of steps that refresh change no bit
// against a run that visits every slot, through list builds and contacts that form and break,
// with and without attraction, on one thread and two.
TEST(IntegrationPairKernel, ReachRefreshesInTeamRunsChangeNoBit) {
    for (const int threads : {1, 2}) {
        for (const double attraction : {0.0, 0.02}) {
            SCOPED_TRACE(testing::Message() << threads << " threads, attraction " << attraction);
            demtest::ThreadCount team(threads);
            double L = 0.0;
            const dem::Particles start = demtest::denseLattice(14, L);
            const dem::ContactParameters law =
                demtest::contactParameters(1.0, 0.5, 0.5, 0.5, attraction);
            const dem::LeesEdwardsBox box(L, L, 0.05, 2.5e-2);
            dem::Simulation plain(start, box, law, demtest::settingsWithSkin(0.2));
            dem::Simulation reference(start, box, law, ThreeRuns::allSlots());
            plain.setup(false);
            reference.setup(false);
            int refreshed = 0, contacts_broken = 0;
            std::size_t previous_contacts = plain.exportHistory().size();
            for (int run = 1; run <= 40; ++run) {
                plain.advance(10);
                reference.advance(10);
                expectSameState(plain, reference, run * 10);
                if (HasFatalFailure()) return;
                // A refresh since the last build moved the reach's reference strain.
                refreshed +=
                    plain.neighborList().reachStrain() != plain.neighborListRecord().strain;
                const std::size_t contacts = plain.exportHistory().size();
                contacts_broken += contacts < previous_contacts;
                previous_contacts = contacts;
            }
            EXPECT_GT(refreshed, 10) << "too few runs refreshed the reach";
            EXPECT_GT(plain.neighborList().buildCount(), 4) << "too few rebuilds";
            EXPECT_GT(contacts_broken, 5) << "too few contacts broke";
        }
    }
}

} // namespace
