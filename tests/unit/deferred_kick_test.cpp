// A step without a sample leaves its second half-kick to the next step's drift pass (one pass over
// the particles instead of two). That may not be visible: a run that samples every step (and so
// kicks at once) must hand out the same bits, through list rebuilds (which renumber the storage),
// wraps across the sheared boundary, and a change the caller makes to the state between steps.
// (The renumbering itself is guarded by the runs restored from list records, UnitPairKernel and
// IntegrationFrozenSample, which start from another storage order.)
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <random>
#include <utility>

namespace {

dem::Particles jammedLattice(int side, double spacing) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> jitter(-0.05, 0.05), speed(-0.1, 0.1);
    std::vector<demtest::Disk> disks;
    for (int iy = 0; iy < side; ++iy)
        for (int ix = 0; ix < side; ++ix)
            disks.push_back({(ix + iy) % 2 == 0 ? 1.0 : 1.3, (ix + 0.5) * spacing + jitter(rng),
                             (iy + 0.5) * spacing + jitter(rng), speed(rng), speed(rng),
                             speed(rng)});
    return demtest::makeParticles(disks);
}

void expectSameParticles(const dem::Particles& p, const dem::Particles& q, int step) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_EQ(p.id[i], q.id[i]) << "step " << step;
        ASSERT_EQ(p.x[i], q.x[i]) << "step " << step << " particle " << i;
        ASSERT_EQ(p.y[i], q.y[i]) << "step " << step << " particle " << i;
        ASSERT_EQ(p.vx[i], q.vx[i]) << "step " << step << " particle " << i;
        ASSERT_EQ(p.vy[i], q.vy[i]) << "step " << step << " particle " << i;
        ASSERT_EQ(p.omega[i], q.omega[i]) << "step " << step << " particle " << i;
        ASSERT_EQ(p.fx[i], q.fx[i]) << "step " << step << " particle " << i;
        ASSERT_EQ(p.torque[i], q.torque[i]) << "step " << step << " particle " << i;
    }
}

// Guards the deferred half-kick: the state handed out after an unsampled step
// equals the state after a sampled one, bit for bit.
TEST(UnitDeferredKick, UnsampledStepsHandOutTheSameState) {
    const int side = 12;
    const double spacing = 1.1;
    const double length = side * spacing;
    const dem::LeesEdwardsBox box(length, length, 0.05, 2e-3); // fast shear: rebuilds, wraps
    const dem::ContactParameters law = demtest::contactParameters(1.0, 1.0, 0.5, 0.5, 0.02);
    const dem::Particles start = jammedLattice(side, spacing);
    dem::Simulation kicked(start, box, law, demtest::settingsWithSkin(0.2));
    dem::Simulation deferred(start, box, law, demtest::settingsWithSkin(0.2));
    kicked.setup(true);
    deferred.setup(false);
    for (int step = 1; step <= 400; ++step) {
        kicked.step(true);
        deferred.step(false);
        if (step % 7 == 0) // look at the state only now and then, as a run does
            expectSameParticles(std::as_const(kicked).particles(),
                                std::as_const(deferred).particles(), step);
        if (step == 150) { // a caller's change between steps, while a half-kick is owed
            kicked.particles().vx[5] += 0.01;
            deferred.particles().vx[5] += 0.01;
        }
    }
    expectSameParticles(kicked.particles(), deferred.particles(), 400);
    EXPECT_GT(deferred.neighborList().buildCount(), 3) << "the run should rebuild its list";
}

// Guards ParticleVirials::renumber: the per-particle pressure of the last sample stays with its
// particles while list builds renumber the storage, and a new sample replaces it.
TEST(UnitDeferredKick, TheLastSamplesParticlePressureFollowsTheParticlesThroughListBuilds) {
    const int side = 12;
    const double spacing = 1.1;
    const double length = side * spacing;
    const dem::LeesEdwardsBox box(length, length, 0.05, 2e-3);
    const dem::ContactParameters law = demtest::contactParameters(1.0, 1.0, 0.5, 0.5, 0.02);
    dem::Simulation sim(jammedLattice(side, spacing), box, law, demtest::settingsWithSkin(0.2));
    sim.setup(true);
    const std::vector<double> sampled = sim.particlePressure(); // by id
    std::size_t loaded = 0;
    for (double p : sampled)
        loaded += p != 0.0;
    ASSERT_GT(loaded, sampled.size() / 2) << "the lattice should be jammed";
    const std::int64_t builds = sim.neighborList().buildCount();
    for (int step = 1; step <= 400; ++step)
        sim.step(false);
    ASSERT_GE(sim.neighborList().buildCount(), builds + 3) << "the run should rebuild its list";
    EXPECT_EQ(sim.particlePressure(), sampled);
    sim.step(true);
    EXPECT_NE(sim.particlePressure(), sampled) << "a new sample replaces the last";
}

} // namespace
