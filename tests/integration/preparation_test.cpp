// The preparation protocol: random placement, damped relaxation of the purely repulsive system
// to KE/N < threshold, from rest, in mechanical equilibrium.
#include "libdem/engine/sim/simulation.hpp"
#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

} // namespace
