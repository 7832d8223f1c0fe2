// Lees-Edwards box: image separations and velocities, wrapping, offset/strain bookkeeping, and
// contacts across the sliding y boundary inside a running simulation.
#include "dem_test_support.hpp"

#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/engine/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace {

using demtest::Disk;

/// Independent Lees-Edwards image search: the y image nearest in y (which fixes the x shift by
/// the offset), then the periodic x image nearest in x.
dem::Separation bruteForceSeparation(const dem::LeesEdwardsBox& box, double xi, double yi,
                                     double xj, double yj) {
    int best_ky = 0;
    for (int ky = -1; ky <= 1; ++ky)
        if (std::fabs(yi - (yj + ky * box.ly())) < std::fabs(yi - (yj + best_ky * box.ly())))
            best_ky = ky;
    dem::Separation best{0.0, yi - (yj + best_ky * box.ly()), best_ky * box.shearRate() * box.ly()};
    double best_abs = std::numeric_limits<double>::infinity();
    for (int kx = -3; kx <= 3; ++kx) {
        const double dx = xi - (xj + best_ky * box.offset() + kx * box.lx());
        if (std::fabs(dx) < best_abs) {
            best_abs = std::fabs(dx);
            best.dx = dx;
        }
    }
    return best;
}

// Guards one hand-worked pair across the y boundary: dx includes the offset, image_vx = +-rate Ly.
TEST(UnitLeesEdwards, SeparationAcrossYBoundaryByHand) {
    dem::LeesEdwardsBox box(10.0, 8.0, 0.05, 0.01);
    box.setStep(137); // offset = 0.05 * 8 * 1.37 = 0.548
    ASSERT_NEAR(box.offset(), 0.548, 1e-14);
    // i near the top, j near the bottom: the nearest image of j is (9.5 + 0.548, 0.3 + 8) above.
    const dem::Separation s = box.separation(1.0, 7.8, 9.5, 0.3);
    EXPECT_NEAR(s.dx, 1.0 - (9.5 + 0.548 - 10.0), 1e-13);
    EXPECT_NEAR(s.dy, 7.8 - 8.3, 1e-13);
    EXPECT_EQ(s.image_vx, 0.05 * 8.0);
    // Seen from j the nearest image of i is in the cell below: (1.0 - 0.548, 7.8 - 8).
    const dem::Separation r = box.separation(9.5, 0.3, 1.0, 7.8);
    EXPECT_NEAR(r.dx, 9.5 - (1.0 - 0.548 + 10.0), 1e-13);
    EXPECT_NEAR(r.dy, 0.3 - (7.8 - 8.0), 1e-13);
    EXPECT_EQ(r.image_vx, -0.05 * 8.0);
    // Away from the y boundary the offset plays no role.
    const dem::Separation m = box.separation(0.2, 4.0, 9.9, 4.5);
    EXPECT_NEAR(m.dx, 0.3, 1e-13);
    EXPECT_NEAR(m.dy, -0.5, 1e-13);
    EXPECT_EQ(m.image_vx, 0.0);
}

// Guards separation() against an independent nearest-image search, for offsets across [0, Lx).
TEST(UnitLeesEdwards, SeparationIsNearestImage) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double lx = 12.5, ly = 9.0, rate = 0.03;
    for (const double offset : {0.0, 1e-13, 3.1, 6.25, 11.9, 12.5 - 1e-12}) {
        dem::LeesEdwardsBox box(lx, ly, rate, 1e-3);
        box.setReference(0, offset, 0.0);
        ASSERT_EQ(box.offset(), offset);
        for (int k = 0; k < 2000; ++k) {
            const double xi = u(rng) * lx, yi = u(rng) * ly, xj = u(rng) * lx, yj = u(rng) * ly;
            const dem::Separation s = box.separation(xi, yi, xj, yj);
            const dem::Separation b = bruteForceSeparation(box, xi, yi, xj, yj);
            ASSERT_NEAR(s.dx, b.dx, 1e-12) << "offset " << offset << " pair " << k;
            ASSERT_NEAR(s.dy, b.dy, 1e-12) << "offset " << offset << " pair " << k;
            ASSERT_EQ(s.image_vx, b.image_vx) << "offset " << offset << " pair " << k;
            ASSERT_LE(std::fabs(s.dx), 0.5 * lx);
            ASSERT_LE(std::fabs(s.dy), 0.5 * ly);
        }
    }
}

// Guards the exact antisymmetry separation(i, j) == -separation(j, i), bit for bit.
TEST(UnitLeesEdwards, SeparationIsExactlyAntisymmetric) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double lx = 17.3, ly = 11.1;
    dem::LeesEdwardsBox box(lx, ly, -0.021, 2.5e-3);
    box.setOrigin(-4.2, 3.3);
    for (const std::int64_t step : {0LL, 1LL, 999LL, 123456789LL}) {
        box.setStep(step);
        for (int k = 0; k < 5000; ++k) {
            const double xi = -4.2 + u(rng) * lx, yi = 3.3 + u(rng) * ly;
            const double xj = -4.2 + u(rng) * lx, yj = 3.3 + u(rng) * ly;
            const dem::Separation a = box.separation(xi, yi, xj, yj);
            const dem::Separation b = box.separation(xj, yj, xi, yi);
            ASSERT_EQ(a.dx, -b.dx);
            ASSERT_EQ(a.dy, -b.dy);
            ASSERT_EQ(a.image_vx, -b.image_vx);
        }
    }
}

// Guards wrap(): crossing y moves x by the offset and vx by the shear velocity, x folds
// periodically.
TEST(UnitLeesEdwards, WrapAcrossYShiftsByOffsetAndShearVelocity) {
    const double lx = 10.0, ly = 8.0, rate = 0.05;
    dem::LeesEdwardsBox box(lx, ly, rate, 0.01);
    box.setOrigin(-2.0, 3.0);
    box.setStep(1000); // offset = 0.05 * 8 * 10 = 4
    const double off = box.offset();
    ASSERT_NEAR(off, 4.0, 1e-12);

    { // leaves through the top: enters from the bottom, x - offset, vx - rate Ly
        double x = 3.5, y = 11.0 + 0.25, vx = 0.1;
        const auto shift = box.wrap(x, y, vx);
        EXPECT_NEAR(y, 3.25, 1e-14);
        EXPECT_NEAR(x, 3.5 - off, 1e-14);
        EXPECT_NEAR(vx, 0.1 - rate * ly, 1e-15);
        EXPECT_NEAR(shift.dx, -off, 1e-14);
        EXPECT_NEAR(shift.dy, -ly, 1e-14);
    }
    { // leaves through the bottom near the right edge: x + offset folds back by Lx
        double x = 7.5, y = 3.0 - 0.25, vx = -0.2;
        const auto shift = box.wrap(x, y, vx);
        EXPECT_NEAR(y, 10.75, 1e-14);
        EXPECT_NEAR(x, 7.5 + off - lx, 1e-14);
        EXPECT_NEAR(vx, -0.2 + rate * ly, 1e-15);
        EXPECT_NEAR(shift.dx, off - lx, 1e-14);
        EXPECT_NEAR(shift.dy, ly, 1e-14);
    }
    { // crossing x only: plain periodic fold, no velocity change
        double x = 8.0 + 0.5, y = 5.0, vx = 0.3;
        box.wrap(x, y, vx);
        EXPECT_NEAR(x, -1.5, 1e-14);
        EXPECT_EQ(y, 5.0);
        EXPECT_EQ(vx, 0.3);
    }
}

// Guards wrap()'s contract [ylo, ylo + Ly) for a particle exactly on the upper y edge: with
// ylo = 0.1, Ly = 10 the edge is 10.1 and 10.1 - 10 rounds to 0.09999999999999964 < ylo.
TEST(UnitLeesEdwards, WrapFromUpperEdgeLandsInsideCell) {
    dem::LeesEdwardsBox box(10.0, 10.0, 0.0, 1e-3);
    box.setOrigin(0.0, 0.1);
    const double yhi = box.ylo() + box.ly();
    double x = 5.0, y = yhi, vx = 0.0;
    box.wrap(x, y, vx);
    EXPECT_GE(y, box.ylo()) << std::hexfloat << "wrapped y = " << y << ", ylo = " << box.ylo();
    EXPECT_LT(y, yhi);

    // The same through a simulation: its constructor wraps every particle into the box.
    const std::vector<Disk> disks = {{1.0, 2.0, yhi, 0.0, 0.0, 0.0},
                                     {1.0, 6.0, 5.0, 0.0, 0.0, 0.0}};
    dem::Simulation sim(demtest::makeParticles(disks), box,
                        demtest::contactParameters(1.0, 1.0, 0.0, 0.0, 0.0),
                        demtest::settingsWithSkin(0.3));
    EXPECT_GE(sim.particles().y[0], box.ylo()) << std::hexfloat << "y = " << sim.particles().y[0];
}

// Guards wrap()'s contract that every result lies in [xlo, xlo + Lx) x [ylo, ylo + Ly), also for a
// particle exactly on the upper edges or a hair outside, with a non-zero origin.
TEST(UnitLeesEdwards, WrapResultStaysInsideHalfOpenCell) {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int failures = 0, x_failures = 0, y_failures = 0;
    for (int k = 0; k < 2000; ++k) {
        const double lx = 5.0 + 30.0 * u(rng), ly = 5.0 + 30.0 * u(rng);
        const double xlo = -50.0 + 100.0 * u(rng), ylo = -50.0 + 100.0 * u(rng);
        dem::LeesEdwardsBox box(lx, ly, 0.01, 1e-3);
        box.setOrigin(xlo, ylo);
        box.setStep(static_cast<std::int64_t>(1e6 * u(rng)));
        const double xhi = xlo + lx, yhi = ylo + ly;
        const double xs[] = {xlo, xhi, std::nextafter(xlo, -1e9), xlo + 0.5 * lx};
        const double ys[] = {ylo, yhi, std::nextafter(yhi, 1e9), std::nextafter(ylo, -1e9),
                             -1e-300 + ylo};
        for (double x0 : xs) {
            for (double y0 : ys) {
                double x = x0, y = y0, vx = 0.0;
                box.wrap(x, y, vx);
                const bool inside_x = x >= xlo && x < xhi, inside_y = y >= ylo && y < yhi;
                x_failures += !inside_x;
                y_failures += !inside_y;
                const bool inside = inside_x && inside_y;
                if (!inside && ++failures <= 5) {
                    ADD_FAILURE() << std::hexfloat << "box [" << xlo << ", " << xhi << ") x ["
                                  << ylo << ", " << yhi << "): (" << x0 << ", " << y0
                                  << ") wrapped to (" << x << ", " << y << ")";
                }
            }
        }
    }
    EXPECT_EQ(x_failures, 0);
    EXPECT_EQ(y_failures, 0);
}

// Guards the offset bookkeeping: offset in [0, Lx) while the strain accumulates without wrapping.
TEST(UnitLeesEdwards, OffsetWrapsAndStrainAccumulates) {
    const double lx = 9.3, ly = 7.0, dt = 2.5e-3;
    const std::int64_t step = 100000000;
    for (const double rate : {5e-3, -5e-3}) {
        SCOPED_TRACE(testing::Message() << "rate = " << rate);
        dem::LeesEdwardsBox box(lx, ly, rate, dt);
        box.setStep(step);
        EXPECT_TRUE(demtest::closeRel(box.strain(), rate * dt * 1e8, 1e-12)) << box.strain();
        EXPECT_GE(box.offset(), 0.0);
        EXPECT_LT(box.offset(), lx);
        const long double unwrapped =
            static_cast<long double>(rate) * ly * dt * static_cast<long double>(step);
        long double expected = std::fmod(unwrapped, static_cast<long double>(lx));
        if (expected < 0) expected += lx;
        EXPECT_NEAR(box.offset(), static_cast<double>(expected), 1e-9);
        EXPECT_EQ(box.shearVelocity(), rate * ly);
    }
    // Small steps: the offset grows by rate Ly dt per step.
    dem::LeesEdwardsBox box(lx, ly, 5e-3, dt);
    double previous = box.offset();
    EXPECT_EQ(previous, 0.0);
    for (std::int64_t k = 1; k <= 10; ++k) {
        box.setStep(k);
        EXPECT_NEAR(box.offset() - previous, 5e-3 * ly * dt, 1e-16);
        previous = box.offset();
    }
}

// Guards changeShearRate(): the offset and strain are continuous and later grow at the new rate.
TEST(UnitLeesEdwards, ShearRateChangeKeepsOffsetContinuous) {
    const double lx = 9.3, ly = 7.0, dt = 2.5e-3;
    dem::LeesEdwardsBox box(lx, ly, 5e-3, dt);
    const std::int64_t step = 12345678;
    box.setStep(step);
    const double offset_before = box.offset();
    const double strain_before = box.strain();
    box.changeShearRate(-2e-3);
    EXPECT_EQ(box.offset(), offset_before);
    EXPECT_EQ(box.strain(), strain_before);
    box.setStep(step); // re-evaluating the same step changes nothing
    EXPECT_EQ(box.offset(), offset_before);
    EXPECT_EQ(box.strain(), strain_before);
    box.setStep(step + 1);
    double expected = offset_before - 2e-3 * ly * dt;
    if (expected < 0.0) expected += lx;
    EXPECT_NEAR(box.offset(), expected, 1e-12);
    EXPECT_NEAR(box.strain(), strain_before - 2e-3 * dt, 1e-12);
    box.setStep(step + 1000);
    expected = std::fmod(offset_before - 2e-3 * ly * dt * 1000 + lx, lx);
    EXPECT_NEAR(box.offset(), expected, 1e-12);
    EXPECT_EQ(box.shearVelocity(), -2e-3 * ly);
}

/// The same sliding pair of unit disks under shear, either straddling the y boundary (one disk
/// about to cross it) or placed in the middle of the box with the image velocity given explicitly.
struct ShearedPair {
    static constexpr double kL = 20.0;
    static constexpr double kRate = 0.01;
    static constexpr double kDt = 1e-3;
    static constexpr std::int64_t kStartStep = 12345;

    static dem::LeesEdwardsBox box() {
        dem::LeesEdwardsBox b(kL, kL, kRate, kDt);
        b.setStep(kStartStep);
        return b;
    }
    static dem::Simulation make(bool across_boundary) {
        const dem::LeesEdwardsBox b = box();
        const double vy = 0.3;
        // i just below the top, j just above the bottom: j's image above sits at (x_i + 0.7, y_i +
        // 0.6).
        const double xi = 6.0, yi = kL - 0.05;
        const double xj_image = xi + 0.7, yj_image = yi + 0.6;
        const double vxj = -0.05;
        std::vector<Disk> disks;
        if (across_boundary) {
            disks = {{1.0, xi, yi, 0.0, vy, 0.0},
                     {1.0, xj_image - b.offset(), yj_image - kL, vxj, vy, 0.0}};
        } else {
            const double shift = 0.5 * kL;
            disks = {{1.0, xi, yi - shift, 0.0, vy, 0.0},
                     {1.0, xj_image, yj_image - shift, vxj + kRate * kL, vy, 0.0}};
        }
        return dem::Simulation(demtest::makeParticles(disks), b,
                               demtest::contactParameters(1.0, 1.0, 0.5, 0.2, 0.0),
                               demtest::settingsWithSkin(0.3));
    }
};

// Guards contacts through the sliding boundary: identical forces to the same pair in the bulk, and
// the spring survives one disk crossing the boundary.
TEST(UnitLeesEdwards, ContactAcrossBoundaryMatchesBulkPairAndKeepsHistory) {
    dem::Simulation edge = ShearedPair::make(true);
    dem::Simulation bulk = ShearedPair::make(false);
    edge.setup(false);
    bulk.setup(false);
    bool crossed = false;
    int crossing_step = -1;
    double previous_torque = 0.0;
    for (int k = 1; k <= 300; ++k) {
        const double y_before = edge.particles().y[0];
        edge.step(false);
        bulk.step(false);
        const dem::Particles& e = edge.particles();
        const dem::Particles& b = bulk.particles();
        if (!crossed && e.y[0] < y_before) {
            crossed = true;
            crossing_step = k;
        }
        ASSERT_LT(e.torque[0], 0.0) << "contact lost or not loaded at step " << k;
        EXPECT_NEAR(e.fx[0], b.fx[0], 1e-12) << "step " << k;
        EXPECT_NEAR(e.fy[0], b.fy[0], 1e-12) << "step " << k;
        EXPECT_NEAR(e.torque[0], b.torque[0], 1e-12) << "step " << k;
        EXPECT_NEAR(e.torque[1], b.torque[1], 1e-12) << "step " << k;
        if (k > 1) { // smooth loading: the torque never jumps (a reset would drop it to ~0)
            EXPECT_LT(std::fabs(e.torque[0] - previous_torque), 1e-4) << "step " << k;
        }
        previous_torque = e.torque[0];
    }
    ASSERT_TRUE(crossed) << "particle 0 never crossed the y boundary";
    EXPECT_GT(crossing_step, 50);
    EXPECT_LT(crossing_step, 250);
    // After the crossing, particle 0 lives at the bottom and carries vx shifted by -rate Ly.
    EXPECT_LT(edge.particles().y[0], 1.0);
    EXPECT_NEAR(edge.particles().vx[0] - bulk.particles().vx[0],
                -ShearedPair::kRate * ShearedPair::kL, 1e-12);
    EXPECT_FALSE(edge.exportHistory().empty());
}

} // namespace
