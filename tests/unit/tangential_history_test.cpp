// Tangential spring of one contact (LAMMPS gran/hooke/history): linear loading, Coulomb cap with
// truncation of the spring, reset on separation, and the torques it exerts. The two disks are made
// very heavy (m = 1e20) and slide by spinning, so the contact geometry stays fixed while v_t is
// constant: |v_t| = r_i w_i + r_j w_j.
#include "dem_test_support.hpp"

#include "libdem/engine/observe/measure.hpp"
#include "libdem/engine/sim/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace {

using demtest::Disk;

constexpr double kHeavy = 1e20;
constexpr double kDi = 1.0, kDj = 1.4;
constexpr double kRi = 0.5 * kDi, kRj = 0.5 * kDj;
constexpr double kDij = kRi + kRj;
constexpr double kR = 1.1; // overlap 0.1, F_n = kn (d_ij - r) = 0.1
constexpr double kDt = 1e-3;
constexpr double kNx = 0.6, kNy = 0.8; // n_ij
constexpr double kWi = 1.0, kWj = 0.5;
constexpr double kVt = kRi * kWi + kRj * kWj; // 0.85

dem::Simulation makeSlidingPair(const dem::ContactParameters& c, double r = kR, double vn = 0.0) {
    const double xi = 10.0, yi = 10.0;
    // vn: (v_i - v_j) . n_ij, given to i alone.
    const std::vector<Disk> disks = {
        {kDi, xi, yi, vn * kNx, vn * kNy, kWi, kHeavy},
        {kDj, xi - r * kNx, yi - r * kNy, 0.0, 0.0, kWj, kHeavy},
    };
    return dem::Simulation(demtest::makeParticles(disks), dem::LeesEdwardsBox(20.0, 20.0, 0.0, kDt),
                           c, demtest::settingsWithSkin(0.3));
}

struct ContactForces {
    double fn; ///< force on i along n_ij (positive: repulsive)
    double ft; ///< force on i along t_ij = z x n_ij
    double nx, ny, r;
};

ContactForces contactForces(const dem::Simulation& sim) {
    const dem::Particles& p = sim.particles();
    const double dx = p.x[0] - p.x[1], dy = p.y[0] - p.y[1];
    const double r = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / r, ny = dy / r;
    return {p.fx[0] * nx + p.fy[0] * ny, -p.fx[0] * ny + p.fy[0] * nx, nx, ny, r};
}

void placeJAt(dem::Simulation& sim, double r) {
    dem::Particles& p = sim.particles();
    p.x[1] = p.x[0] - r * kNx;
    p.y[1] = p.y[0] - r * kNy;
}

dem::ContactParameters frictional(double kt = 1.0, double mu = 0.5, double gamma_n = 0.0) {
    return demtest::contactParameters(1.0, kt, mu, gamma_n, 0.0);
}

// Guards linear loading |F_t| = kt |v_t| t, the Coulomb cap mu |F_n|, and F_t opposing the sliding.
TEST(UnitTangentialHistory, LoadsLinearlyThenCapsAtCoulombLimit) {
    const double kt = 1.0, mu = 0.5;
    dem::Simulation sim = makeSlidingPair(frictional(kt, mu));
    sim.setup(false);
    const double cap = mu * (kDij - kR);
    bool reached_cap = false;
    for (int k = 1; k <= 150; ++k) {
        sim.step(false);
        const ContactForces f = contactForces(sim);
        ASSERT_TRUE(demtest::closeRel(f.fn, kDij - kR, 1e-12)) << "geometry drifted at step " << k;
        // v_t = -(r_i w_i + r_j w_j) t, so the spring force on i points along +t.
        const double loading = kt * kVt * kDt * k;
        if (loading < cap * (1.0 - 1e-9)) {
            EXPECT_TRUE(demtest::closeRel(f.ft, loading, 1e-10))
                << "step " << k << ": " << f.ft << " vs " << loading;
        } else {
            reached_cap = true;
            EXPECT_TRUE(demtest::closeRel(f.ft, cap, 1e-12))
                << "step " << k << ": " << f.ft << " vs cap " << cap;
        }
    }
    EXPECT_TRUE(reached_cap);
}

// Guards the truncation of the spring at the cap: reversing the sliding unloads it at once.
TEST(UnitTangentialHistory, ReversalUnloadsTruncatedSpringImmediately) {
    const double kt = 1.0, mu = 0.5;
    dem::Simulation sim = makeSlidingPair(frictional(kt, mu));
    sim.setup(false);
    for (int k = 0; k < 150; ++k)
        sim.step(false); // far past the cap (~59 steps)
    const double cap = mu * (kDij - kR);
    ASSERT_TRUE(demtest::closeRel(contactForces(sim).ft, cap, 1e-12));

    sim.particles().omega[0] = -sim.particles().omega[0];
    sim.particles().omega[1] = -sim.particles().omega[1];
    const double per_step = kt * kVt * kDt;
    int k = 1;
    for (; cap - per_step * k > -cap * (1.0 - 1e-9); ++k) {
        sim.step(false);
        const double expected = cap - per_step * k;
        EXPECT_NEAR(contactForces(sim).ft, expected, 1e-12) << "reversal step " << k;
    }
    // Loaded the other way until the opposite cap.
    for (int extra = 0; extra < 20; ++extra, ++k) {
        sim.step(false);
        EXPECT_TRUE(demtest::closeRel(contactForces(sim).ft, -cap, 1e-12)) << "reversal step " << k;
    }
}

// Guards the reset of the spring to exactly zero when the pair separates (and only then).
TEST(UnitTangentialHistory, SpringResetsWhenPairSeparates) {
    const double kt = 1.0, mu = 0.5;
    dem::Simulation sim = makeSlidingPair(frictional(kt, mu));
    sim.setup(false);
    const double per_step = kt * kVt * kDt;
    for (int k = 0; k < 20; ++k)
        sim.step(false);
    ASSERT_TRUE(demtest::closeRel(contactForces(sim).ft, 20 * per_step, 1e-10));

    // Still touching at a smaller overlap: the spring is kept (and is now below the lower cap).
    placeJAt(sim, 1.15);
    sim.step(false);
    EXPECT_TRUE(demtest::closeRel(contactForces(sim).ft, 21 * per_step, 1e-9))
        << contactForces(sim).ft;
    ASSERT_FALSE(sim.exportHistory().empty());

    // Separated (r > d_ij, still in the neighbour list): no force, and every spring is exactly
    // zero.
    placeJAt(sim, 1.25);
    sim.step(false);
    ASSERT_EQ(sim.neighborList().entryCount(), 2u);
    EXPECT_EQ(sim.particles().fx[0], 0.0);
    EXPECT_EQ(sim.particles().torque[0], 0.0);
    EXPECT_TRUE(sim.exportHistory().empty());
    for (double s : sim.neighborList().history().sx)
        EXPECT_EQ(s, 0.0);
    for (double s : sim.neighborList().history().sy)
        EXPECT_EQ(s, 0.0);

    // Touching again: loading restarts from zero.
    placeJAt(sim, kR);
    sim.step(false);
    EXPECT_TRUE(demtest::closeRel(contactForces(sim).ft, per_step, 1e-10)) << contactForces(sim).ft;
}

// Guards run set-up semantics: set-up evaluates the springs without advancing them.
TEST(UnitTangentialHistory, SetupDoesNotAdvanceSprings) {
    dem::Simulation sim = makeSlidingPair(frictional());
    sim.setup(false);
    EXPECT_EQ(sim.particles().torque[0], 0.0);
    sim.setup(false);
    EXPECT_EQ(sim.particles().torque[0], 0.0);
    for (int k = 0; k < 10; ++k)
        sim.step(false);
    const double ft_step = contactForces(sim).ft;
    const double torque_step = sim.particles().torque[0];
    ASSERT_NE(torque_step, 0.0);
    for (int k = 0; k < 3; ++k) {
        sim.setup(false);
        EXPECT_TRUE(demtest::closeRel(contactForces(sim).ft, ft_step, 1e-14));
        EXPECT_TRUE(demtest::closeRel(sim.particles().torque[0], torque_step, 1e-14));
    }
}

// Guards the torque: -r_i (n x F_t)_z on i, same sign on j with ratio r_i / r_j, opposing the spin.
TEST(UnitTangentialHistory, TorquesOnBothDisksFollowFromTheTangentialForce) {
    dem::Simulation sim = makeSlidingPair(frictional());
    sim.setup(false);
    for (int k = 1; k <= 100; ++k) { // loading and capped regimes
        sim.step(k % 25 == 0);
        const dem::Particles& p = sim.particles();
        const ContactForces f = contactForces(sim);
        // F_t = ft t with t = z x n, so (n x F_t)_z = ft.
        const double expected_i = -kRi * f.ft;
        EXPECT_TRUE(demtest::closeRel(p.torque[0], expected_i, 1e-10)) << "step " << k;
        EXPECT_LT(p.torque[0], 0.0) << "friction must brake the positive spin";
        EXPECT_LT(p.torque[1], 0.0);
        EXPECT_TRUE(demtest::closeRel(p.torque[0] / p.torque[1], kRi / kRj, 1e-13)) << "step " << k;
        // Newton's third law for the tangential force as well.
        EXPECT_EQ(p.fx[1], -p.fx[0]);
        EXPECT_EQ(p.fy[1], -p.fy[0]);
        if (k % 25 == 0) { // sampled: tangential stress -(1/A) r_x F_t,y, C_tau = +1 for one pair
            const dem::Observables& o = sim.observables();
            const double rx = p.x[0] - p.x[1];
            const double ft_y = f.ft * f.nx; // t = (-n_y, n_x)
            const int tan = static_cast<int>(dem::VirialPart::Tangential);
            EXPECT_TRUE(demtest::closeRel(o.part[tan].xy, -(1.0 / 400.0) * rx * ft_y, 1e-10))
                << o.part[tan].xy;
            EXPECT_EQ(o.torque_sign_correlation, 1.0);
            EXPECT_TRUE(demtest::closeRel(
                o.torque_rms,
                std::sqrt(0.5 * (p.torque[0] * p.torque[0] + p.torque[1] * p.torque[1])), 1e-14));
        }
    }
}

// Guards frictionless disks (mu = 0): spinning, sliding contacts carry no torque at all.
TEST(UnitTangentialHistory, FrictionlessContactsExertNoTorque) {
    dem::Simulation sim = makeSlidingPair(demtest::contactParameters(1.0, 1.0, 0.0, 0.0, 0.0));
    sim.setup(false);
    for (int k = 0; k < 50; ++k) {
        sim.step(false);
        EXPECT_EQ(sim.particles().torque[0], 0.0);
        EXPECT_EQ(sim.particles().torque[1], 0.0);
        EXPECT_LT(std::fabs(contactForces(sim).ft), 1e-15);
    }
    EXPECT_TRUE(sim.exportHistory().empty());
}

// Guards the cap mu |kn (d - r) + F_d|: normal damping enters the Coulomb limit.
TEST(UnitTangentialHistory, CapIncludesNormalDamping) {
    // Stiff spring (capped on the first step); gamma_n chosen so m_red gamma_n = 0.05 for m = 1e20.
    const double mu = 0.5;
    const double gamma_n = 0.05 / (0.5 * kHeavy);
    const double vn = -0.4; // approaching: F_d = +0.02 adds to the repulsion
    dem::Simulation sim = makeSlidingPair(frictional(1e3, mu, gamma_n), kR, vn);
    sim.setup(false);
    sim.step(false);
    const ContactForces f = contactForces(sim);
    const double elastic = kDij - f.r;
    const double damping = -0.05 * vn;
    EXPECT_TRUE(demtest::closeRel(f.fn, elastic + damping, 1e-9)) << f.fn;
    EXPECT_TRUE(demtest::closeRel(f.ft, mu * (elastic + damping), 1e-9)) << f.ft;
    EXPECT_GT(std::fabs(f.ft - mu * elastic), 1e-3);
}

} // namespace
