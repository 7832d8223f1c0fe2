// The preparation protocol: random placement, damped relaxation of the purely repulsive system
// to KE/N < threshold, from rest, in mechanical equilibrium.
#include "libdem/engine/sim/simulation.hpp"
#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>

namespace {

// Guards: relaxation reaches the criterion while the kinetic energy falls, ends at rest, keeps
// the springs of the relaxed contacts, and leaves the packing force-balanced.
TEST(IntegrationPreparation, RelaxesToMechanicalEquilibrium) {
    dem::PreparationSettings s;
    s.n = 256;
    s.phi = 0.78;
    s.seed = 5;
    dem::ContactParameters c;
    c.attraction = 1e-3; // must be ignored: the prepared system is purely repulsive
    const dem::PreparedState st = dem::prepare(s, c);
    EXPECT_LT(st.kinetic_energy_per_particle, 1e-8);
    EXPECT_GT(st.relaxation_steps, 100);
    for (std::size_t i = 0; i < st.particles.size(); ++i) {
        ASSERT_EQ(st.particles.vx[i], 0.0);
        ASSERT_EQ(st.particles.omega[i], 0.0);
    }
    // Forces of the relaxed state (without drag, without attraction) nearly balance: with the
    // springs handed over (without them the largest force is about 100 times larger here).
    ASSERT_FALSE(st.history.empty()) << "the relaxed contacts' springs";
    dem::ContactParameters repulsive = c;
    repulsive.attraction = 0.0;
    dem::Simulation sim(st.particles, dem::LeesEdwardsBox(st.box_length, st.box_length, 0.0, s.dt),
                        repulsive, {});
    sim.importHistory(st.history);
    sim.setup(true);
    double worst = 0.0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i)
        worst = std::max(worst, std::hypot(sim.particles().fx[i], sim.particles().fy[i]));
    EXPECT_LT(worst, 1e-3);
    EXPECT_LT(sim.observables().max_overlap, 0.05);
}

// Guards the interruptible relaxation: stopped after k steps, saved as the plain values a
// checkpoint holds, and continued in a new Relaxation, it ends in the same prepared state, bit
// for bit, as a relaxation that never stopped, for stops early, midway and one step before the
// end. Without the restored neighbour list (nullptr) the continuation agrees only to round-off,
// which this test would catch.
TEST(IntegrationPreparation, AStoppedRelaxationContinuesToTheSameBits) {
    dem::PreparationSettings s;
    s.n = 128;
    s.phi = 0.80;
    s.seed = 3;
    s.ke_threshold = 1e-6;
    const dem::ContactParameters c;
    const dem::PreparedState whole = dem::prepare(s, c);
    for (const std::int64_t stop_at :
         {std::int64_t{1}, whole.relaxation_steps / 2, whole.relaxation_steps - 1}) {
        SCOPED_TRACE(stop_at);
        dem::Relaxation first(s, c);
        std::int64_t steps = 0;
        ASSERT_FALSE(first.run([&] { return ++steps >= stop_at; }));
        ASSERT_EQ(first.step(), stop_at);
        const dem::Simulation& sim = first.simulation();
        const dem::NeighborListRecord list = sim.neighborListRecord();
        dem::Relaxation second(s, c, sim.particles(), sim.box(), sim.exportHistory(), &list,
                               first.step());
        ASSERT_TRUE(second.run({}));
        const dem::PreparedState resumed = second.finish();
        EXPECT_EQ(resumed.relaxation_steps, whole.relaxation_steps);
        EXPECT_EQ(std::memcmp(&resumed.kinetic_energy_per_particle,
                              &whole.kinetic_energy_per_particle, sizeof(double)),
                  0);
        ASSERT_EQ(resumed.particles.size(), whole.particles.size());
        for (std::size_t i = 0; i < whole.particles.size(); ++i) {
            ASSERT_EQ(std::memcmp(&resumed.particles.x[i], &whole.particles.x[i], sizeof(double)),
                      0)
                << i;
            ASSERT_EQ(std::memcmp(&resumed.particles.y[i], &whole.particles.y[i], sizeof(double)),
                      0)
                << i;
        }
        ASSERT_EQ(resumed.history.size(), whole.history.size());
        for (std::size_t q = 0; q < whole.history.size(); ++q) {
            ASSERT_EQ(resumed.history[q].id_i, whole.history[q].id_i);
            ASSERT_EQ(std::memcmp(&resumed.history[q].sx, &whole.history[q].sx, sizeof(double)), 0);
            ASSERT_EQ(std::memcmp(&resumed.history[q].sy, &whole.history[q].sy, sizeof(double)), 0);
        }
    }
}

} // namespace
