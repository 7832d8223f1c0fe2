// Hard corners of parameter space that must stay numerically stable, one or two disks at a
// time, a few steps each (the scenes that run long or prepare a packing are in
// tests/integration/hard_cases_test.cpp).
#include "dem_test_support.hpp"

#include "libdem/engine/sim/simulation.hpp"
#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace {

using demtest::Disk;
using demtest::makeSimulation;

// Guards: a grazing contact (overlap 1e-12 d0) gives finite, Coulomb-bounded forces and torques.
// The disks spin in the same sense and do not translate, so the contact lasts and slides (v_t =
// -(r_i w_i + r_j w_j) = -3) at every step: the spring is truncated to mu |F_n| of a normal force
// of about 1e-12 and the torque is the radius times it.
TEST(UnitHardCases, GrazingContactIsFiniteAndBounded) {
    dem::ContactParameters c;
    dem::Simulation sim = makeSimulation(
        {Disk{1.0, 5.0, 5.0, 0.0, 0.0, 3.0}, Disk{1.0, 6.0 - 1e-12, 5.0, 0.0, 0.0, 3.0}}, 20.0, 0.0,
        c);
    sim.setup(false);
    for (int k = 1; k <= 50; ++k) {
        sim.step(false);
        const auto& p = sim.particles();
        ASSERT_TRUE(std::isfinite(p.fx[0] + p.fy[0] + p.torque[0])) << "step " << k;
        // The pair lies along x: fx is the normal force (elastic and damping), fy the tangential.
        const double normal = -p.fx[0], tangential = std::abs(p.fy[0]);
        ASSERT_GT(normal, 0.5e-12) << "step " << k << ": the grazing contact is not felt";
        ASSERT_LT(normal, 2e-12) << "step " << k;
        ASSERT_LE(tangential, c.mu * normal * (1.0 + 1e-12)) << "step " << k << ": above the cap";
        ASSERT_GE(tangential, c.mu * normal * (1.0 - 1e-9)) << "step " << k << ": not sliding";
        ASSERT_LE(std::abs(p.torque[0]), p.radius[0] * c.mu * normal * (1.0 + 1e-12))
            << "step " << k;
    }
}

// Guards: a pair whose contact is made and broken on alternate steps restarts its spring from
// exactly zero every time (no memory of earlier touches).
TEST(UnitHardCases, ContactMadeAndBrokenEachStepResetsHistoryExactly) {
    dem::ContactParameters c;
    c.gamma_n = 0.0;
    // Heavy disks spinning in opposite senses: v_t is fixed and the geometry does not move.
    const double big = 1e20;
    dem::Simulation sim = makeSimulation(
        {Disk{1.0, 5.0, 5.0, 0.0, 0.0, 0.3, big}, Disk{1.0, 6.0, 5.0, 0.0, 0.0, 0.3, big}}, 20.0,
        0.0, c);
    sim.setup(false);
    double first_spring = -1.0;
    for (int k = 0; k < 40; ++k) {
        auto& p = sim.particles();
        p.x[1] = p.x[0] + (k % 2 == 0 ? 1.0 - 1e-3 : 1.0 + 1e-3); // touching, then apart
        p.vx[0] = p.vx[1] = p.vy[0] = p.vy[1] = 0.0;
        sim.step(false);
        const auto h = sim.exportHistory();
        if (k % 2 == 1) {
            EXPECT_TRUE(h.empty()) << "step " << k << ": spring survived a separation";
        } else {
            ASSERT_EQ(h.size(), 1u);
            const double s = std::hypot(h[0].sx, h[0].sy);
            if (first_spring < 0) first_spring = s;
            EXPECT_EQ(s, first_spring)
                << "step " << k << ": the spring remembered an earlier touch";
        }
    }
    EXPECT_NEAR(first_spring, 2 * 0.5 * 0.3 * 2.5e-3,
                1e-15); // |v_t| dt, v_t = -(r_i w_i + r_j w_j)
}

// Guards: sgn(0) = 0 in C_tau: a contact whose torques are exactly zero counts as uncorrelated.
TEST(UnitHardCases, TorqueSignCorrelationUsesSignOfZero) {
    dem::ContactParameters c;
    // Pair A slides (equal-sign torques); pair B rests in contact (torques exactly zero).
    dem::Simulation sim =
        makeSimulation({Disk{1.0, 3.0, 3.0, 0.0, 0.0, 1.0}, Disk{1.0, 3.9, 3.0, 0.0, 0.0, 1.0},
                        Disk{1.0, 10.0, 10.0}, Disk{1.0, 10.9, 10.0}},
                       20.0, 0.0, c);
    sim.step(true);
    const auto& p = sim.particles();
    ASSERT_NE(p.torque[0], 0.0);
    ASSERT_EQ(p.torque[2], 0.0);
    ASSERT_EQ(p.torque[3], 0.0);
    EXPECT_DOUBLE_EQ(sim.observables().coordination, 1.0);
    EXPECT_EQ(sim.observables().torque_sign_correlation, 0.5); // (1 + 1 + 0 + 0) / 4 list entries
}

// Guards: Coulomb slip exactly at the threshold: kt|s| == mu|F_n| is not truncated, one ulp more
// is.
TEST(UnitHardCases, CoulombCapExactlyAtThreshold) {
    dem::ContactParameters c;
    c.gamma_n = 0.0;
    auto springAfterSetup = [&](double spring) {
        dem::Simulation sim =
            makeSimulation({Disk{1.0, 5.0, 5.0}, Disk{1.0, 5.9375, 5.0}}, 20.0, 0.0, c);
        sim.importHistory({{1, 2, 0.0, spring}});
        sim.setup(false); // evaluates the spring without advancing it
        return std::make_pair(sim.exportHistory().at(0).sy, sim.particles().fy[0]);
    };
    // The threshold as the kernel computes it: mu |kn (d - r) / r * r|.
    const double r = 0.9375, ccel = 1.0 * (1.0 - r) * (1.0 / r);
    const double threshold = std::fabs(ccel * r);
    const auto [kept, force] = springAfterSetup(threshold);
    EXPECT_EQ(kept, threshold);
    EXPECT_EQ(force, -threshold);
    const double above = std::nextafter(threshold, 1.0);
    const auto [cut, capped] = springAfterSetup(above);
    EXPECT_LT(cut, above);
    EXPECT_NEAR(cut, threshold, 1e-16);
    EXPECT_NEAR(capped, -threshold, 1e-16);
}

// Guards: at step 1e8 the offset is still exact (computed from the step count, wrapped) and the
// strain accumulates separately, in a running simulation.
TEST(UnitHardCases, OffsetAndStrainExactAfterOneHundredMillionSteps) {
    dem::ContactParameters c;
    const double rate = 5e-3, dt = 2.5e-3, l = 20.0;
    dem::LeesEdwardsBox box(l, l, rate, dt);
    const std::int64_t start = 100000000;
    box.setStep(start);
    dem::Simulation sim(
        demtest::makeParticles({Disk{1.0, 5.0, 0.3, 0.2, 0.0}, Disk{1.0, 5.5, 19.6}}), box, c, {});
    sim.setup(false);
    for (int k = 0; k < 200; ++k)
        sim.step(false);
    const std::int64_t step = start + 200;
    EXPECT_EQ(sim.stepCount(), step);
    const double strain = rate * dt * static_cast<double>(step);
    EXPECT_NEAR(sim.box().strain(), strain, 1e-12 * strain);
    const double offset = std::fmod(rate * l * dt * static_cast<double>(step), l);
    EXPECT_NEAR(sim.box().offset(), offset, 1e-9);
    EXPECT_GE(sim.box().offset(), 0.0);
    EXPECT_LT(sim.box().offset(), l);
    for (double v : sim.particles().x)
        EXPECT_TRUE(std::isfinite(v));
}

// Guards: a non-finite value stops the step with a diagnosis naming the particle.
TEST(UnitHardCases, GuardNamesTheNonFiniteParticle) {
    dem::ContactParameters c;
    dem::Simulation sim = makeSimulation({Disk{1.0, 5.0, 5.0}, Disk{1.0, 8.0, 5.0}}, 20.0, 0.0, c);
    sim.setup(false);
    sim.particles().vx[1] = std::numeric_limits<double>::quiet_NaN();
    try {
        sim.step(false);
        FAIL() << "a NaN velocity passed";
    } catch (const dem::NumericalFailure& e) {
        EXPECT_NE(std::string(e.what()).find("particle id 2"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("step 1"), std::string::npos) << e.what();
    }
}

// Guards: an overlap past the guard stops a sample step and names both particles.
TEST(UnitHardCases, GuardStopsExcessiveOverlap) {
    dem::ContactParameters c;
    c.kn = 1e-3; // far too soft for the impact speed
    dem::SimulationSettings settings;
    settings.max_overlap_fraction = 0.5;
    dem::Simulation sim(
        demtest::makeParticles({Disk{1.0, 5.0, 5.0, 1.0, 0.0}, Disk{1.0, 6.01, 5.0, -1.0, 0.0}}),
        dem::LeesEdwardsBox(20.0, 20.0, 0.0, 2.5e-3), c, settings);
    sim.setup(false);
    try {
        for (int k = 0; k < 2000; ++k)
            sim.step(true);
        FAIL() << "an overlap beyond half the contact distance passed";
    } catch (const dem::NumericalFailure& e) {
        EXPECT_NE(std::string(e.what()).find("particles id 1 and 2"), std::string::npos)
            << e.what();
    }
}

} // namespace
