// Hard corners of parameter space that must stay numerically stable (kept small for the suite;
// bench/hardcases/run-heavy.sh runs the same scenes at N = 8192).
#include "dem_test_support.hpp"

#include "libdem/engine/sim/simulation.hpp"
#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace {

using demtest::Disk;

dem::Simulation makeSimulation(const std::vector<Disk>& disks, double box, double rate,
                               const dem::ContactParameters& c) {
    return dem::Simulation(demtest::makeParticles(disks),
                           dem::LeesEdwardsBox(box, box, rate, 2.5e-3), c, {});
}

dem::Simulation preparedSystem(int n, double phi, double attraction, double rate,
                               std::uint64_t seed) {
    dem::PreparationSettings s;
    s.n = n;
    s.phi = phi;
    s.seed = seed;
    dem::ContactParameters c;
    dem::PreparedState st = dem::prepare(s, c);
    c.attraction = attraction;
    dem::SimulationSettings settings;
    settings.max_overlap_fraction = 0.0; // the tests measure overlaps themselves
    dem::Simulation sim(st.particles, dem::LeesEdwardsBox(st.box_length, st.box_length, rate, s.dt),
                        c, settings);
    sim.importHistory(st.history);
    sim.setup(true);
    return sim;
}

struct Extremes {
    double max_overlap_fraction = 0.0;
    double max_kinetic_energy = 0.0;
    bool finite = true;
};

Extremes shear(dem::Simulation& sim, int steps, int sample_every) {
    Extremes e;
    for (int k = 1; k <= steps; ++k) {
        const bool sample = k % sample_every == 0;
        sim.step(sample);
        if (!sample) continue;
        const dem::Observables& o = sim.observables();
        e.finite &= std::isfinite(o.total.xy) && std::isfinite(o.kinetic_energy) &&
                    std::isfinite(o.total.pressure());
        e.max_overlap_fraction = std::max(e.max_overlap_fraction, o.max_overlap_fraction);
        e.max_kinetic_energy = std::max(
            e.max_kinetic_energy, o.kinetic_energy / static_cast<double>(sim.particles().size()));
    }
    return e;
}

// Guards: the jammed, thickened corner (phi = 0.81, a = 1e-3) at the paper's highest rate and at
// ten times it stays finite with bounded overlaps and kinetic energy.
TEST(UnitHardCases, JammedCohesiveAtHighestRatesStaysBounded) {
    for (double rate : {5e-3, 5e-2}) {
        dem::Simulation sim = preparedSystem(256, 0.81, 1e-3, rate, 11);
        const Extremes e = shear(sim, 6000, 25);
        EXPECT_TRUE(e.finite) << "rate " << rate;
        // Soft disks (kn = 1) overlap more the faster they are sheared; both stay well below the
        // run guard (0.6 d_ij) and far from interpenetration.
        EXPECT_LT(e.max_overlap_fraction, rate < 1e-2 ? 0.2 : 0.55) << "rate " << rate;
        // Kinetic energy per particle bounded by a few times the affine value (rate L)^2.
        const double affine = std::pow(rate * sim.box().ly(), 2);
        EXPECT_LT(e.max_kinetic_energy, 2.0 * affine) << "rate " << rate;
        RecordProperty("max_overlap_fraction_rate_" + std::to_string(rate),
                       std::to_string(e.max_overlap_fraction));
        std::printf(
            "[ hard case ] phi 0.81, a 1e-3, rate %g: max overlap %.3f d_ij, max KE/N %.3g\n", rate,
            e.max_overlap_fraction, e.max_kinetic_energy);
    }
}

// Guards: near-jamming relaxation from random placement (large initial overlaps at phi = 0.81)
// reaches KE/N < 1e-8 without stalling, at the top and the bottom of the paper's range.
TEST(UnitHardCases, NearJammingRelaxationReachesCriterion) {
    for (double phi : {0.81, 0.73}) {
        dem::PreparationSettings s;
        s.n = 256;
        s.phi = phi;
        s.seed = 4;
        s.max_steps = 600000;
        const dem::PreparedState st = dem::prepare(s, {});
        EXPECT_LT(st.kinetic_energy_per_particle, 1e-8) << "phi " << phi;
        std::printf("[ hard case ] relaxation at phi %.2f: %lld steps\n", phi,
                    static_cast<long long>(st.relaxation_steps));
    }
}

// Guards: two disks placed almost on top of each other (r = 1e-9) are pushed apart finitely.
TEST(UnitHardCases, NearlyCoincidentDisksSeparate) {
    dem::ContactParameters c;
    dem::Simulation sim =
        makeSimulation({Disk{1.0, 5.0, 5.0}, Disk{1.4, 5.0 + 1e-9, 5.0}}, 20.0, 0.0, c);
    sim.setup(false);
    for (int k = 0; k < 4000; ++k)
        sim.step(false);
    const auto& p = sim.particles();
    EXPECT_TRUE(std::isfinite(p.x[0]) && std::isfinite(p.vx[1]));
    EXPECT_GT(std::abs(p.x[1] - p.x[0]), 1.2); // apart: beyond d_ij = 1.2
}

// Guards: strong attraction at low phi and a low rate over many Lees-Edwards offset wraps:
// clusters form, nothing becomes non-finite, y momentum (not driven) stays zero.
TEST(UnitHardCases, AttractiveClustersOverManyOffsetWraps) {
    dem::Simulation sim = preparedSystem(128, 0.73, 1e-3, 1e-2, 2);
    int wraps = 0;
    double previous_offset = sim.box().offset();
    for (int k = 1; k <= 120000; ++k) { // strain 3: three wraps of the offset
        sim.step(k % 2000 == 0);
        if (sim.box().offset() < previous_offset) ++wraps;
        previous_offset = sim.box().offset();
    }
    EXPECT_EQ(wraps, 3);
    const auto& p = sim.particles();
    double py = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_TRUE(std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i]));
        py += p.mass[i] * p.vy[i];
    }
    EXPECT_LT(std::abs(py), 1e-11);
    EXPECT_GT(sim.observables().coordination, 0.5);
    EXPECT_NEAR(sim.box().strain(), 3.0, 1e-12);
}

// Guards: a head-on collision at the largest relative speeds of the highest rate keeps the
// analytic restitution of the linear spring-dashpot, e = exp(-gamma_n t_c / 2).
TEST(UnitHardCases, FastHeadOnCollisionRestitution) {
    for (double v : {0.05, 0.5}) {
        dem::ContactParameters c;
        c.mu = 0.0;
        dem::Simulation sim = makeSimulation(
            {Disk{1.0, 5.0, 5.0, v / 2, 0.0}, Disk{1.0, 6.0 + 1e-6, 5.0, -v / 2, 0.0}}, 20.0, 0.0,
            c);
        sim.setup(false);
        for (int k = 0; k < 4000; ++k)
            sim.step(false);
        const auto& p = sim.particles();
        const double m_red = 0.5, omega = std::sqrt(1.0 / m_red - 0.25);
        const double e = std::exp(-0.5 * M_PI / omega);
        EXPECT_NEAR((p.vx[1] - p.vx[0]) / v, e, 2e-3) << "v " << v;
    }
}

// Guards: a grazing contact (overlap 1e-12 d0) gives finite, Coulomb-bounded forces and torques.
TEST(UnitHardCases, GrazingContactIsFiniteAndBounded) {
    dem::ContactParameters c;
    dem::Simulation sim = makeSimulation(
        {Disk{1.0, 5.0, 5.0, 0.0, 0.1, 3.0}, Disk{1.0, 6.0 - 1e-12, 5.0, 0.0, -0.1, -3.0}}, 20.0,
        0.0, c);
    sim.setup(false);
    for (int k = 0; k < 50; ++k) {
        sim.step(false);
        const auto& p = sim.particles();
        ASSERT_TRUE(std::isfinite(p.fx[0] + p.fy[0] + p.torque[0]));
        ASSERT_LT(std::abs(p.torque[0]), 1e-9);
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
