// Normal contact law of one isolated pair (small d = 1, large d = 1.4, m = d^2): conservative
// branches of F_c, their continuity, normal damping, per-particle pressure and the stress split.
#include "dem_test_support.hpp"

#include "libdem/engine/observe/measure.hpp"
#include "libdem/engine/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using demtest::Disk;

constexpr double kDi = 1.0;
constexpr double kDj = 1.4;
constexpr double kDij = 0.5 * (kDi + kDj); // sum of radii = 1.2
constexpr double kBox = 20.0;
// Unit vector n_ij = (r_i - r_j) / r, with both components non-zero.
constexpr double kNx = 0.6;
constexpr double kNy = 0.8;
constexpr double kXi = 9.3;
constexpr double kYi = 9.6;

/// Independent statement of eq. (fc): F_c(r) for one pair, positive = repulsive.
double analyticFc(double r, double d, double a, double kn = 1.0) {
    const double r_m = (1.0 + a) * d;
    const double l_c = (1.0 + 2.0 * a) * d;
    if (r < r_m) return kn * (d - r);
    if (r < l_c) return -kn * (l_c - r);
    return 0.0;
}

struct PairVelocities {
    double vxi = 0.0, vyi = 0.0, wi = 0.0, vxj = 0.0, vyj = 0.0, wj = 0.0;
};

/// Disk i at (kXi, kYi), disk j at r_i - r n, in a 20 x 20 box without shear.
dem::Simulation makePair(double r, const dem::ContactParameters& c, const PairVelocities& v = {},
                         int profile_bins = 0) {
    const std::vector<Disk> disks = {
        {kDi, kXi, kYi, v.vxi, v.vyi, v.wi},
        {kDj, kXi - r * kNx, kYi - r * kNy, v.vxj, v.vyj, v.wj},
    };
    return dem::Simulation(demtest::makeParticles(disks),
                           dem::LeesEdwardsBox(kBox, kBox, 0.0, 1e-3), c,
                           demtest::settingsWithSkin(0.3, profile_bins));
}

/// The stored separation r_ij of the pair (the geometry the kernel actually sees).
struct Geometry {
    double dx, dy, r;
};
Geometry geometryOf(const dem::Simulation& sim) {
    const dem::Particles& p = sim.particles();
    const double dx = p.x[0] - p.x[1];
    const double dy = p.y[0] - p.y[1];
    return {dx, dy, std::sqrt(dx * dx + dy * dy)};
}

/// Scalar normal force on i along n_ij measured from the simulation.
double measuredNormalForce(const dem::Simulation& sim) {
    const Geometry g = geometryOf(sim);
    const dem::Particles& p = sim.particles();
    return (p.fx[0] * g.dx + p.fy[0] * g.dy) / g.r;
}

double conservativeForceAt(double r, double a) {
    dem::Simulation sim = makePair(r, demtest::contactParameters(1.0, 1.0, 0.5, 0.0, a));
    sim.setup(false);
    return measuredNormalForce(sim);
}

// Guards eq. (fc) in every branch: force on i is F_c n_ij, on j its exact negation, no torque.
TEST(UnitTwoDiskForce, ConservativeForceMatchesEveryBranch) {
    for (const double a : {1e-3, 0.05}) {
        const double r_m = (1.0 + a) * kDij;
        const double l_c = (1.0 + 2.0 * a) * kDij;
        const std::vector<double> separations = {
            0.7 * kDij,                // deep overlap
            kDij * (1.0 - 1e-6),       // just touching
            kDij + 0.5 * (r_m - kDij), // attractive, rising branch
            r_m + 0.5 * (l_c - r_m),   // attractive, falling branch
            l_c * (1.0 + 1e-6),        // just beyond the cutoff
            l_c + 0.2,                 // beyond the cutoff, still in the neighbour list
        };
        for (const double r0 : separations) {
            SCOPED_TRACE(testing::Message() << "a = " << a << ", r = " << r0);
            dem::Simulation sim = makePair(r0, demtest::contactParameters(1.0, 1.0, 0.5, 0.3, a));
            ASSERT_EQ(sim.neighborList().entryCount(), 2u) << "pair must be in the list";
            sim.setup(false);
            const dem::Particles& p = sim.particles();
            const Geometry g = geometryOf(sim);
            const double f = analyticFc(g.r, kDij, a);
            const double fx = f * g.dx / g.r;
            const double fy = f * g.dy / g.r;
            EXPECT_TRUE(demtest::closeRel(p.fx[0], fx, 1e-12)) << p.fx[0] << " vs " << fx;
            EXPECT_TRUE(demtest::closeRel(p.fy[0], fy, 1e-12)) << p.fy[0] << " vs " << fy;
            EXPECT_EQ(p.fx[1], -p.fx[0]);
            EXPECT_EQ(p.fy[1], -p.fy[0]);
            EXPECT_EQ(p.torque[0], 0.0);
            EXPECT_EQ(p.torque[1], 0.0);
            if (g.r >= l_c) {
                EXPECT_EQ(p.fx[0], 0.0);
                EXPECT_EQ(p.fy[0], 0.0);
            }
        }
    }
}

// Guards the sign convention: overlap pushes i away from j, the shell pulls it back.
TEST(UnitTwoDiskForce, RepulsionPushesApartAttractionPullsTogether) {
    const double a = 0.05;
    EXPECT_GT(conservativeForceAt(0.9 * kDij, a), 0.0);
    EXPECT_LT(conservativeForceAt((1.0 + 0.5 * a) * kDij, a), 0.0);
    EXPECT_LT(conservativeForceAt((1.0 + 1.5 * a) * kDij, a), 0.0);
}

// Guards continuity of F_c at d_ij, r_m (value -a kn d_ij) and l_c, approached from both sides.
TEST(UnitTwoDiskForce, ConservativeForceIsContinuousAtBranchPoints) {
    const double a = 0.05;
    const double eps = 1e-9;
    const double tol = 1e-12; // position round-off is ~1e-15
    const double r_m = (1.0 + a) * kDij;
    const double l_c = (1.0 + 2.0 * a) * kDij;

    const double below_d = conservativeForceAt(kDij - eps, a);
    const double above_d = conservativeForceAt(kDij + eps, a);
    EXPECT_GT(below_d, 0.0);
    EXPECT_NEAR(below_d, eps, tol);
    EXPECT_LT(above_d, 0.0);
    EXPECT_NEAR(above_d, -eps, tol);

    const double minimum = -a * kDij;
    EXPECT_NEAR(conservativeForceAt(r_m - eps, a), minimum + eps, tol);
    EXPECT_NEAR(conservativeForceAt(r_m + eps, a), minimum + eps, tol);
    EXPECT_NEAR(conservativeForceAt(r_m, a), minimum, tol);

    const double below_lc = conservativeForceAt(l_c - eps, a);
    EXPECT_LT(below_lc, 0.0);
    EXPECT_NEAR(below_lc, -eps, tol);
    EXPECT_EQ(conservativeForceAt(l_c + eps, a), 0.0);
}

// Guards eq. (fd): F_d = -m_red gamma_n v_n on a contact, no damping in the attractive shell.
TEST(UnitTwoDiskForce, NormalDampingActsOnContactsOnly) {
    const double a = 0.05;
    const double gamma_n = 0.7;
    const dem::ContactParameters c = demtest::contactParameters(1.0, 1.0, 0.5, gamma_n, a);
    // i moves along +n_ij, j along -n_ij: v_n = (v_i - v_j) . n_ij = 0.3 + 0.2.
    PairVelocities v;
    v.vxi = 0.3 * kNx;
    v.vyi = 0.3 * kNy;
    v.vxj = -0.2 * kNx;
    v.vyj = -0.2 * kNy;
    const double m_i = kDi * kDi, m_j = kDj * kDj;
    const double m_red = m_i * m_j / (m_i + m_j);

    {
        dem::Simulation sim = makePair(0.9 * kDij, c, v);
        sim.setup(false);
        const dem::Particles& p = sim.particles();
        const Geometry g = geometryOf(sim);
        const double vn = ((p.vx[0] - p.vx[1]) * g.dx + (p.vy[0] - p.vy[1]) * g.dy) / g.r;
        EXPECT_NEAR(vn, 0.5, 1e-14);
        const double f = (kDij - g.r) - m_red * gamma_n * vn;
        EXPECT_TRUE(demtest::closeRel(p.fx[0], f * g.dx / g.r, 1e-12)) << p.fx[0];
        EXPECT_TRUE(demtest::closeRel(p.fy[0], f * g.dy / g.r, 1e-12)) << p.fy[0];
        EXPECT_EQ(p.fx[1], -p.fx[0]);
        EXPECT_EQ(p.fy[1], -p.fy[0]);
    }
    {
        const double r_shell = (1.0 + 0.5 * a) * kDij;
        dem::Simulation moving = makePair(r_shell, c, v);
        dem::Simulation resting = makePair(r_shell, c);
        moving.setup(false);
        resting.setup(false);
        EXPECT_LT(resting.particles().fx[0], 0.0);
        EXPECT_EQ(moving.particles().fx[0], resting.particles().fx[0]);
        EXPECT_EQ(moving.particles().fy[0], resting.particles().fy[0]);
    }
}

// Guards that the attractive shell carries no friction: sliding and spinning disks get no torque
// and no tangential force, only eq. (fc) along n_ij.
TEST(UnitTwoDiskForce, AttractiveShellExertsNoTorqueOrTangentialForce) {
    const double a = 0.05;
    PairVelocities v;
    v.vxi = 0.4 * kNy; // tangential sliding
    v.vyi = -0.4 * kNx;
    v.wi = 2.0;
    v.wj = -1.0;
    dem::Simulation sim =
        makePair((1.0 + 0.5 * a) * kDij, demtest::contactParameters(1.0, 1.0, 1.0, 0.5, a), v);
    sim.setup(false);
    for (int s = 0; s < 20; ++s) {
        sim.step(false);
        ASSERT_LT(sim.particles().fx[0], 0.0) << "pair left the shell at step " << s;
        EXPECT_EQ(sim.particles().torque[0], 0.0);
        EXPECT_EQ(sim.particles().torque[1], 0.0);
        const Geometry g = geometryOf(sim);
        const dem::Particles& p = sim.particles();
        const double tangential = (p.fy[0] * g.dx - p.fx[0] * g.dy) / g.r;
        const double fc = analyticFc(g.r, kDij, a);
        EXPECT_LE(std::fabs(tangential), 1e-14 * std::fabs(fc)) << "step " << s;
        EXPECT_TRUE(demtest::closeRel(measuredNormalForce(sim), fc, 1e-10)) << "step " << s;
    }
}

// Guards p_i^(c) = r F_c / (pi d_i^2): conservative only, positive in compression, negative in the
// shell.
TEST(UnitTwoDiskForce, ParticlePressureFromConservativeForce) {
    const double a = 0.05;
    PairVelocities v; // approaching pair, so damping is non-zero but must not enter p_i
    v.vxi = -0.3 * kNx;
    v.vyi = -0.3 * kNy;
    for (const double r0 : {0.9 * kDij, (1.0 + 1.5 * a) * kDij}) {
        SCOPED_TRACE(testing::Message() << "r = " << r0);
        dem::Simulation sim = makePair(r0, demtest::contactParameters(1.0, 1.0, 0.5, 0.8, a), v);
        sim.setup(true);
        const std::vector<double> pressure = sim.particlePressure();
        ASSERT_EQ(pressure.size(), 2u);
        const double r = geometryOf(sim).r;
        const double fc = analyticFc(r, kDij, a);
        const double expected_i = r * fc / (std::numbers::pi * kDi * kDi);
        const double expected_j = r * fc / (std::numbers::pi * kDj * kDj);
        EXPECT_TRUE(demtest::closeRel(pressure[0], expected_i, 1e-12))
            << pressure[0] << " vs " << expected_i;
        EXPECT_TRUE(demtest::closeRel(pressure[1], expected_j, 1e-12))
            << pressure[1] << " vs " << expected_j;
        if (r < kDij) {
            EXPECT_GT(pressure[0], 0.0);
        } else {
            EXPECT_LT(pressure[0], 0.0);
        }
    }
}

// Guards the stress of one pair: sigma_xy = -(1/A) r_x F_y per part, parts + kinetic = total.
TEST(UnitTwoDiskForce, StressDecompositionOfOnePair) {
    const double a = 0.05;
    const double gamma_n = 0.6;
    const double area = kBox * kBox;
    PairVelocities v; // normal and tangential motion: non-zero damping and kinetic stress
    v.vxi = 0.25;
    v.vyi = -0.1;
    v.vxj = -0.15;
    v.vyj = 0.2;
    const int rep = static_cast<int>(dem::VirialPart::Repulsive);
    const int att = static_cast<int>(dem::VirialPart::Attractive);
    const int dis = static_cast<int>(dem::VirialPart::Dissipative);
    const int tan = static_cast<int>(dem::VirialPart::Tangential);
    const double m_i = kDi * kDi, m_j = kDj * kDj;
    const double m_red = m_i * m_j / (m_i + m_j);

    for (const double r0 : {0.9 * kDij, (1.0 + 1.5 * a) * kDij}) {
        SCOPED_TRACE(testing::Message() << "r = " << r0);
        dem::Simulation sim =
            makePair(r0, demtest::contactParameters(1.0, 1.0, 0.5, gamma_n, a), v, 1);
        sim.setup(true);
        const dem::Observables& o = sim.observables();
        const dem::Particles& p = sim.particles();
        const Geometry g = geometryOf(sim);
        const double fc = analyticFc(g.r, kDij, a);
        const double conservative_xy = -(1.0 / area) * (g.dx * (fc * g.dy / g.r));
        const double conservative_yx = -(1.0 / area) * (g.dy * (fc * g.dx / g.r));

        EXPECT_DOUBLE_EQ(o.total.xy, o.kinetic.xy + o.part[rep].xy + o.part[att].xy +
                                         o.part[dis].xy + o.part[tan].xy);
        EXPECT_DOUBLE_EQ(o.total.xx, o.kinetic.xx + o.part[rep].xx + o.part[att].xx +
                                         o.part[dis].xx + o.part[tan].xx);
        EXPECT_NE(o.kinetic.xy, 0.0);
        EXPECT_EQ(o.part[tan].xy, 0.0) << "set-up does not load the springs";

        if (g.r < kDij) {
            const double vn = ((p.vx[0] - p.vx[1]) * g.dx + (p.vy[0] - p.vy[1]) * g.dy) / g.r;
            const double fd = -m_red * gamma_n * vn;
            ASSERT_NE(fd, 0.0);
            EXPECT_TRUE(demtest::closeRel(o.part[rep].xy, conservative_xy, 1e-12))
                << o.part[rep].xy;
            EXPECT_TRUE(demtest::closeRel(o.part[rep].yx, conservative_yx, 1e-12))
                << o.part[rep].yx;
            EXPECT_TRUE(demtest::closeRel(o.part[dis].xy,
                                          -(1.0 / area) * (g.dx * (fd * g.dy / g.r)), 1e-12))
                << o.part[dis].xy;
            EXPECT_EQ(o.part[att].xy, 0.0);
            EXPECT_EQ(o.part[att].xx, 0.0);
            EXPECT_GT(o.part[rep].pressure(), 0.0);
            EXPECT_DOUBLE_EQ(o.coordination, 1.0);
            EXPECT_NEAR(o.max_overlap, kDij - g.r, 1e-14);
        } else {
            EXPECT_TRUE(demtest::closeRel(o.part[att].xy, conservative_xy, 1e-12))
                << o.part[att].xy;
            EXPECT_EQ(o.part[rep].xy, 0.0);
            EXPECT_EQ(o.part[dis].xy, 0.0);
            EXPECT_LT(o.part[att].pressure(), 0.0);
            EXPECT_EQ(o.coordination, 0.0);
        }
    }
}

} // namespace
