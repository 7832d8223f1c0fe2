// A frame's interacting pairs (Simulation::pairs, the FramePair records of schema 1.5) against
// the contact law worked out by hand: a contact, a pair in the attractive shell and a pair out of
// range; a contact across the Lees-Edwards boundary; and, for a dense sheared packing, the pairs'
// forces summed per particle against the kernel's own forces and torques.
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using demtest::Disk;

// kn = 1, gamma_n = 0.5, a = 0.1 (l_c = 1.2 d_ij). Disks of d = 1 and mass 1 (m_red = 1/2):
//  1-2 overlap by 0.1 and approach at 0.02: F_c = 0.1, v_n = (v_1 - v_2) . n_12 = -0.02 with
//      n_12 = (-1, 0), F_d = -eta_n v_n = -(0.5 * 0.5) * (-0.02) = 0.005;
//  1-3 are 1.05 apart (shell): F_c = kn max(d - r, r - l_c) = -0.05, no damping, no friction;
//  1-4 are 1.3 apart: beyond l_c, not a pair.
TEST(UnitFramePairs, ContactShellAndOutOfRangeAsTheLawGivesThem) {
    const std::vector<Disk> disks = {{1.0, 3.0, 3.0, 0.01, 0.0, 0.0, 1.0},
                                     {1.0, 3.9, 3.0, -0.01, 0.0, 0.0, 1.0},
                                     {1.0, 3.0, 4.05, 0.0, 0.0, 0.0, 1.0},
                                     {1.0, 3.0, 1.7, 0.0, 0.0, 0.0, 1.0}};
    dem::Simulation sim = demtest::makeSimulation(
        disks, 8.0, 0.0, demtest::contactParameters(1.0, 1.0, 0.5, 0.5, 0.1));
    sim.recordPairs(true);
    sim.setup(true);
    ASSERT_TRUE(sim.pairs().has_value());
    const std::vector<dem::FramePair>& pairs = *sim.pairs();
    ASSERT_EQ(pairs.size(), 2u);
    const dem::FramePair& contact = pairs[0];
    EXPECT_EQ(contact.id_i, 1);
    EXPECT_EQ(contact.id_j, 2);
    EXPECT_NEAR(contact.normal_conservative, 0.1, 1e-14);
    EXPECT_NEAR(contact.normal_dissipative, 0.005, 1e-14);
    EXPECT_EQ(contact.tangential_x, 0.0); // set-up: the spring is zero
    EXPECT_EQ(contact.tangential_y, 0.0);
    const dem::FramePair& shell = pairs[1];
    EXPECT_EQ(shell.id_i, 1);
    EXPECT_EQ(shell.id_j, 3);
    EXPECT_NEAR(shell.normal_conservative, -0.05, 1e-14);
    EXPECT_EQ(shell.normal_dissipative, 0.0);
    EXPECT_EQ(shell.tangential_x, 0.0);

    sim.recordPairs(false);
    sim.step(true);
    EXPECT_FALSE(sim.pairs().has_value()) << "a sample that did not record pairs has none";
}

// Offset 0.5 of a box 4 x 4: the image of disk 2 (at y = 3.35) below the cell sits at
// (x - 0.5, 3.35 - 4) = (1.0, -0.65), 0.95 under disk 1 at (1.0, 0.3): a contact across y = 0,
// with F_c = kn (1 - 0.95) = 0.05 along n_12 = (0, 1); at rest in the lab frame, the image moves
// at -shear_velocity along x, perpendicular to n_12, so F_d = 0.
TEST(UnitFramePairs, ContactAcrossTheLeesEdwardsBoundary) {
    dem::LeesEdwardsBox box(4.0, 4.0, 0.1, 2.5e-3);
    box.setStep(500); // offset = 0.1 * 4 * 2.5e-3 * 500 = 0.5
    ASSERT_NEAR(box.offset(), 0.5, 1e-12);
    const std::vector<Disk> disks = {{1.0, 1.0, 0.3}, {1.0, 1.5, 3.35}};
    dem::Simulation sim(demtest::makeParticles(disks), box,
                        demtest::contactParameters(1.0, 1.0, 0.5, 0.5, 0.0),
                        demtest::settingsWithSkin(0.3));
    sim.recordPairs(true);
    sim.setup(true);
    ASSERT_TRUE(sim.pairs().has_value());
    ASSERT_EQ(sim.pairs()->size(), 1u);
    const dem::FramePair& p = sim.pairs()->front();
    EXPECT_EQ(p.id_i, 1);
    EXPECT_EQ(p.id_j, 2);
    EXPECT_NEAR(p.normal_conservative, 0.05, 1e-12);
    EXPECT_NEAR(p.normal_dissipative, 0.0, 1e-15);
    EXPECT_NEAR(sim.particles().fy[0], 0.05, 1e-12) << "pushed up, away from the image below";
}

// A sheared dense packing with friction and attraction, sampled after 200 steps: each particle's
// force is the sum over its pairs of (F_c + F_d) n_ij + F_t, and its torque -R_i n_ij x F_t, to
// round-off (the kernel sums the same terms in another order).
TEST(UnitFramePairs, PairForcesSumToEachParticlesForceAndTorque) {
    double length = 0.0;
    dem::Particles start = demtest::denseLattice(8, length);
    const dem::LeesEdwardsBox box(length, length, 1e-2, 2.5e-3);
    dem::Simulation sim(start, box, demtest::contactParameters(1.0, 0.5, 0.5, 0.5, 0.05),
                        demtest::settingsWithSkin(0.2));
    sim.setup(false);
    for (int s = 0; s < 199; ++s)
        sim.step(false);
    sim.recordPairs(true);
    sim.step(true);
    ASSERT_TRUE(sim.pairs().has_value());
    const dem::Particles& p = sim.particles(); // ascending ids 1..N: index = id - 1
    const dem::LeesEdwardsBox& b = sim.box();
    std::vector<double> fx(p.size(), 0.0), fy(p.size(), 0.0), tq(p.size(), 0.0);
    std::size_t with_friction = 0;
    for (const dem::FramePair& e : *sim.pairs()) {
        const auto i = static_cast<std::size_t>(e.id_i - 1),
                   j = static_cast<std::size_t>(e.id_j - 1);
        double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
        if (dy > 0.5 * b.ly()) {
            dy -= b.ly();
            dx -= b.offset();
        } else if (dy < -0.5 * b.ly()) {
            dy += b.ly();
            dx += b.offset();
        }
        dx -= b.lx() * std::round(dx / b.lx());
        const double r = std::hypot(dx, dy), nx = dx / r, ny = dy / r;
        const double fn = e.normal_conservative + e.normal_dissipative;
        const double ex = fn * nx + e.tangential_x, ey = fn * ny + e.tangential_y;
        fx[i] += ex;
        fy[i] += ey;
        fx[j] -= ex;
        fy[j] -= ey;
        const double cross = nx * e.tangential_y - ny * e.tangential_x;
        tq[i] -= p.radius[i] * cross;
        tq[j] -= p.radius[j] * cross;
        with_friction += e.tangential_x != 0.0 || e.tangential_y != 0.0;
    }
    ASSERT_GT(with_friction, p.size() / 2) << "the scene should load the springs";
    for (std::size_t i = 0; i < p.size(); ++i) {
        EXPECT_NEAR(fx[i], p.fx[i], 1e-13) << "id " << p.id[i];
        EXPECT_NEAR(fy[i], p.fy[i], 1e-13) << "id " << p.id[i];
        EXPECT_NEAR(tq[i], p.torque[i], 1e-13) << "id " << p.id[i];
    }
}

} // namespace
