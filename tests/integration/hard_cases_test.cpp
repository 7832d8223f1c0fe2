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
using demtest::makeSimulation;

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
TEST(IntegrationHardCases, JammedCohesiveAtHighestRatesStaysBounded) {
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
// reaches KE/N < 1e-8 without stalling, at the top and the bottom of the paper's range. prepare()
// throws when the criterion is not met within max_steps; here the packing it hands back must be
// relaxed as well: the placement's overlaps of almost a diameter resolved and the forces on every
// disk nearly balanced (a kinetic energy that merely dipped below the threshold leaves them
// unbalanced), within far fewer steps than the cap (about 140000 and 55000 now).
TEST(IntegrationHardCases, NearJammingRelaxationReachesCriterion) {
    for (double phi : {0.81, 0.73}) {
        SCOPED_TRACE(testing::Message() << "phi " << phi);
        dem::PreparationSettings s;
        s.n = 256;
        s.phi = phi;
        s.seed = 4;
        s.max_steps = 600000;
        // The placement prepare() starts from.
        const double l = dem::boxLengthFor(s.n, s.phi, s.diameter_ratio);
        dem::Simulation placed(dem::placeRandomly(s.n, l, s.diameter_ratio, s.seed),
                               dem::LeesEdwardsBox(l, l, 0.0, s.dt), {}, {});
        placed.setup(true);
        const double placed_overlap = placed.observables().max_overlap_fraction;
        ASSERT_GT(placed_overlap, 0.5) << "the placement should overlap deeply";

        const dem::PreparedState st = dem::prepare(s, {});
        EXPECT_LT(st.kinetic_energy_per_particle, 1e-8);
        EXPECT_LT(st.relaxation_steps, 250000) << "the relaxation should not crawl to the cap";
        // The relaxed disks evaluated afresh, without drag.
        dem::Simulation relaxed(
            st.particles, dem::LeesEdwardsBox(st.box_length, st.box_length, 0.0, s.dt), {}, {});
        relaxed.importHistory(st.history);
        relaxed.setup(true);
        double worst_force = 0.0;
        for (std::size_t i = 0; i < relaxed.particles().size(); ++i)
            worst_force = std::max(
                worst_force, std::hypot(relaxed.particles().fx[i], relaxed.particles().fy[i]));
        const double relaxed_overlap = relaxed.observables().max_overlap_fraction;
        EXPECT_LT(relaxed_overlap, 0.1) << "overlaps of " << placed_overlap << " d_ij at placement";
        EXPECT_LT(worst_force, 1e-3) << "the largest force on a relaxed disk";
        std::printf("[ hard case ] relaxation at phi %.2f: %lld steps, largest overlap %.3f -> "
                    "%.3g d_ij, largest force %.2g\n",
                    phi, static_cast<long long>(st.relaxation_steps), placed_overlap,
                    relaxed_overlap, worst_force);
    }
}

// Guards: two disks placed almost on top of each other (r = 1e-9) are pushed apart finitely.
TEST(IntegrationHardCases, NearlyCoincidentDisksSeparate) {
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
TEST(IntegrationHardCases, AttractiveClustersOverManyOffsetWraps) {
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
TEST(IntegrationHardCases, FastHeadOnCollisionRestitution) {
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

} // namespace
