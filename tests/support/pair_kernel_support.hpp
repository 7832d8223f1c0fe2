#pragma once
// The comparisons that tests/unit/pair_kernel_test.cpp and tests/integration/pair_kernel_test.cpp
// share: two runs' states bit for bit, and a run against the run that visits every slot and the
// run restored from its list record.
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

namespace demtest {

inline void expectSameState(const dem::Simulation& a, const dem::Simulation& b, int step) {
    ASSERT_EQ(demtest::firstDifference(a.particles(), b.particles()), "") << "step " << step;
    ASSERT_EQ(demtest::firstSpringDifference(a.exportHistory(), b.exportHistory()), "")
        << "step " << step;
}

/// The run under test and its two references: one that visits every slot, and one restored from
/// the run's list record before each step.
struct ThreeRuns {
    dem::ContactParameters law;
    dem::Simulation plain, reference;

    ThreeRuns(const dem::Particles& start, const dem::LeesEdwardsBox& box,
              const dem::ContactParameters& contact)
        : law(contact), plain(start, box, contact, demtest::settingsWithSkin(0.2)),
          reference(start, box, contact, allSlots()) {
        plain.setup(false);
        reference.setup(false);
    }
    static dem::SimulationSettings allSlots() {
        dem::SimulationSettings s = demtest::settingsWithSkin(0.2);
        s.skip_unreachable_slots = false;
        return s;
    }
    /// One step of all three, compared bit for bit (a fatal failure stops the caller's test).
    void step(int k) {
        dem::Simulation restored(plain.particles(), plain.box(), law,
                                 demtest::settingsWithSkin(0.2));
        restored.restoreNeighborList(plain.neighborListRecord());
        restored.importHistory(plain.exportHistory());
        plain.step(false);
        restored.step(false);
        reference.step(false);
        expectSameState(plain, restored, k);
        expectSameState(plain, reference, k);
    }
};

} // namespace demtest
