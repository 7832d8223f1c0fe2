// The per-particle pressure p_i^(c) = sum_j r_ij . F_ij^(c) / (pi d_i^2) (the conservative force
// alone) of many particles at once, against a brute-force sum over all pairs: each particle must
// get its own sums, whatever storage order the list build chose for the kernel.
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

// Guards the mapping from the kernel's sample to the particles (ParticleVirials::beginSample,
// store and operator[]), which the global stress, a sum over all particles, cannot see.
TEST(UnitParticlePressure, EachParticleGetsItsOwnContactsSum) {
    double length = 0.0;
    const dem::Particles start = demtest::denseLattice(10, length);
    const dem::LeesEdwardsBox box(length, length, 0.0, 1e-3);
    // Repulsion, damping and friction: only the repulsion may enter p_i (no attraction here).
    const dem::ContactParameters law = demtest::contactParameters(1.0, 1.0, 0.5, 0.5, 0.0);
    dem::Simulation sim(start, box, law, demtest::settingsWithSkin(0.2));
    sim.setup(true);
    const std::vector<double> pressure = sim.particlePressure(); // by id: the order of `start`

    std::vector<double> expected(start.size(), 0.0);
    std::size_t distinct = 0;
    for (std::size_t i = 0; i < start.size(); ++i) {
        for (std::size_t j = 0; j < start.size(); ++j) {
            if (i == j) continue;
            double dx = start.x[i] - start.x[j], dy = start.y[i] - start.y[j];
            dx -= length * std::round(dx / length);
            dy -= length * std::round(dy / length);
            const double r = std::hypot(dx, dy);
            const double d_ij = start.radius[i] + start.radius[j];
            if (r < d_ij) expected[i] += r * (d_ij - r); // r_ij . F_ij with kn = 1
        }
        const double d_i = 2.0 * start.radius[i];
        expected[i] /= std::numbers::pi * d_i * d_i;
        distinct += i > 0 && expected[i] != expected[i - 1];
    }
    ASSERT_GT(distinct, start.size() / 2) << "the scene should load its particles unevenly";
    ASSERT_EQ(pressure.size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i)
        EXPECT_TRUE(demtest::closeRel(pressure[i], expected[i], 1e-12, 1e-15))
            << "id " << start.id[i] << ": " << pressure[i] << " against " << expected[i];
}

} // namespace
