#pragma once
// The scene and the comparison that tests/unit/team_steps_test.cpp and
// tests/integration/team_steps_test.cpp share: Simulation::advance against one step() per
// step, bit for bit.
#include "dem_test_support.hpp"

#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>

namespace demtest {

inline dem::Particles movingRandomState(int n, double phi, std::uint64_t seed, double& box_length) {
    constexpr double kRatio = 1.4;
    box_length = dem::boxLengthFor(n, phi, kRatio);
    dem::Particles p = dem::placeRandomly(n, box_length, kRatio, seed);
    std::mt19937_64 rng(seed + 1);
    std::uniform_real_distribution<double> u(-0.2, 0.2);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.vx[i] = u(rng);
        p.vy[i] = u(rng);
        p.omega[i] = u(rng);
    }
    return p;
}

struct Scene {
    dem::Particles start;
    dem::LeesEdwardsBox box{1.0, 1.0, 0.0, 1.0};
    dem::ContactParameters law;
    dem::SimulationSettings settings;
};

inline Scene shearedScene(double drag) {
    Scene s;
    double length = 0.0;
    s.start = movingRandomState(300, 0.82, 7, length); // N not a multiple of 16: a partial block
    s.box = dem::LeesEdwardsBox(length, length, 0.05, 2.5e-3); // fast: builds and wraps
    s.law = demtest::contactParameters(1.0, 0.5, 0.5, 0.5, 0.02);
    s.settings = demtest::settingsWithSkin(0.2);
    s.settings.drag = drag;
    return s;
}

// Guards Simulation::advance against one step() per step, bit for bit, on 1 and 2 threads.
inline void expectAdvanceMatchesSteps(const Scene& scene, int threads) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    dem::Simulation stepped(scene.start, scene.box, scene.law, scene.settings);
    dem::Simulation advanced(scene.start, scene.box, scene.law, scene.settings);
    stepped.setup(false);
    advanced.setup(false);
    // Runs of several lengths, with a sampled step and a caller's change between some of them.
    const int runs[] = {1, 37, 120, 5, 200};
    for (int k = 0; k < 5; ++k) {
        for (int s = 0; s < runs[k]; ++s)
            stepped.step(false);
        advanced.advance(runs[k]);
        ASSERT_EQ(stepped.stepCount(), advanced.stepCount());
        if (k == 2) {
            stepped.particles().vy[7] += 0.01;
            advanced.particles().vy[7] += 0.01;
        }
        if (k == 3) {
            stepped.step(true);
            advanced.step(true);
            EXPECT_EQ(stepped.observables().total.xy, advanced.observables().total.xy);
        }
        ASSERT_EQ(demtest::firstDifference(stepped.particles(), advanced.particles()), "")
            << "after run " << k << " on " << threads << " thread(s)";
        ASSERT_EQ(demtest::firstSpringDifference(stepped.exportHistory(), advanced.exportHistory()),
                  "")
            << "after run " << k << " on " << threads << " thread(s)";
    }
    EXPECT_EQ(stepped.box().offset(), advanced.box().offset());
    EXPECT_EQ(stepped.neighborList().buildCount(), advanced.neighborList().buildCount());
    EXPECT_GT(advanced.neighborList().buildCount(), 4) << "the runs should rebuild the list";
    EXPECT_FALSE(advanced.exportHistory().empty()) << "the scene should have springs";
    omp_set_num_threads(saved);
}

} // namespace demtest
