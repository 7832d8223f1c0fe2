// A large system takes each neighbour list's skin from how long the last list lived (SkinPolicy).
// The rule itself; and that it stays invisible where it must: no interacting pair missed with the
// skin changing from list to list (neighbor_list_test), the same bits on any thread count, and a
// restart from a checkpoint, through the run file, continuing with the skins of the run it
// continues.
#include "dem_test_support.hpp"

#include "libdem/engine/neighbor/skin_policy.hpp"
#include "libdem/format/run_file.hpp"
#include "libdem/protocol/preparation.hpp"
#include "libdem/protocol/state_exchange.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <set>
#include <string>

namespace {

// Guards the rule: a list that lived as long as the target keeps its skin, one that lived longer
// or shorter scales it, by at most 2 per build, within [thinnest, largest]; fixed, the largest.
TEST(UnitSkinPolicy, TheSkinFollowsTheLastListsLifetimeWithinItsBounds) {
    dem::SkinPolicy fixed;
    fixed.largest = 0.3;
    EXPECT_EQ(fixed.next(0.1, 5), 0.3);
    EXPECT_EQ(fixed.next(0.3, 100000), 0.3);
    EXPECT_EQ(fixed.first(), 0.3);

    dem::SkinPolicy adaptive = fixed;
    adaptive.adaptive = true;
    adaptive.target_lifetime = 400;
    EXPECT_EQ(adaptive.first(), dem::SkinPolicy::kFirst);
    EXPECT_DOUBLE_EQ(adaptive.next(0.2, 400), 0.2);
    EXPECT_DOUBLE_EQ(adaptive.next(0.2, 800), 0.1);
    EXPECT_DOUBLE_EQ(adaptive.next(0.1, 320), 0.125);
    EXPECT_DOUBLE_EQ(adaptive.next(0.2, 100000), 0.1) << "at most halved";
    EXPECT_DOUBLE_EQ(adaptive.next(0.1, 1), 0.2) << "at most doubled";
    EXPECT_DOUBLE_EQ(adaptive.next(0.1, 0), 0.2) << "a list rebuilt at once";
    EXPECT_DOUBLE_EQ(adaptive.next(0.2, 1), 0.3) << "never above the scene's skin";
    EXPECT_DOUBLE_EQ(adaptive.next(0.06, 100000), dem::SkinPolicy::kThinnest);
    dem::SkinPolicy thin = adaptive;
    thin.largest = 0.02; // a scene's skin below the thinnest stays as given
    EXPECT_DOUBLE_EQ(thin.next(0.02, 100000), 0.02);
    EXPECT_EQ(thin.first(), 0.02);
}

/// A sheared scene whose lists live long against a short target lifetime, so that the skin
/// adapts within a few hundred steps (a system of 300, adapting as one of 32768 would).
dem::SimulationSettings adaptiveSettings() {
    dem::SimulationSettings s = demtest::settingsWithSkin(0.3);
    s.adaptive_skin_from = 0;
    s.skin_target_lifetime = 25;
    return s;
}

struct AdaptiveScene {
    dem::Particles start;
    dem::LeesEdwardsBox box{1.0, 1.0, 0.0, 1.0};
    dem::ContactParameters law = demtest::contactParameters(1.0, 0.5, 0.5, 0.5, 0.02);
    AdaptiveScene() {
        constexpr double kRatio = 1.4;
        const double length = dem::boxLengthFor(300, 0.82, kRatio);
        start = dem::placeRandomly(300, length, kRatio, 11);
        std::mt19937_64 rng(12);
        std::uniform_real_distribution<double> u(-0.1, 0.1);
        for (std::size_t i = 0; i < start.size(); ++i) {
            start.vx[i] = u(rng);
            start.vy[i] = u(rng);
        }
        box = dem::LeesEdwardsBox(length, length, 0.02, 2.5e-3);
    }
};

/// The skins of the lists a run used, one per build, sampled at each of `runs` advance() calls.
std::set<double> runAndCollectSkins(dem::Simulation& sim, int runs, int steps_per_run) {
    std::set<double> skins{sim.neighborList().skin()};
    for (int r = 0; r < runs; ++r) {
        sim.advance(steps_per_run);
        skins.insert(sim.neighborList().skin());
    }
    return skins;
}

// Guards: the skin really adapts in this scene (else the tests below prove nothing), and two
// threads give the bits of one with it (the decision is the trajectory's, not the team's).
TEST(UnitSkinPolicy, AnAdaptedSkinGivesTheSameBitsOnOneAndTwoThreads) {
    const AdaptiveScene scene;
    dem::Simulation one(scene.start, scene.box, scene.law, adaptiveSettings());
    dem::Simulation two(scene.start, scene.box, scene.law, adaptiveSettings());
    one.setup(false);
    two.setup(false);
    std::set<double> skins_one, skins_two;
    {
        demtest::ThreadCount threads(1);
        skins_one = runAndCollectSkins(one, 20, 30);
    }
    {
        demtest::ThreadCount threads(2);
        skins_two = runAndCollectSkins(two, 20, 30);
    }
    EXPECT_GE(skins_one.size(), 3u) << "the skin should change from list to list";
    EXPECT_LT(*skins_one.begin(), 0.3);
    EXPECT_EQ(skins_one, skins_two);
    EXPECT_EQ(demtest::firstDifference(one.particles(), two.particles()), "");
    EXPECT_EQ(demtest::firstSpringDifference(one.exportHistory(), two.exportHistory()), "");
}

// Guards the checkpoint's list skin (/checkpoints/list_skin): a run written to a run file at
// steps where its list has an adapted skin, read back and restored, continues with the bits of
// the uninterrupted run, rebuilding at the same steps with the same skins. Without the recorded
// skin the restored list would take the scene's 0.3 and sum in another order.
TEST(IntegrationSkinPolicy, ARestartContinuesWithTheRecordedSkinBitForBit) {
    const AdaptiveScene scene;
    const std::string path = testing::TempDir() + "skin_policy_restart.h5";
    std::remove(path.c_str());
    dem::RunParameters params;
    params.n = static_cast<int>(scene.start.size());
    params.contact = scene.law;
    params.shear_rate = scene.box.shearRate();
    params.dt = scene.box.dt();
    params.skin = 0.3;
    dem::Simulation run(scene.start, scene.box, scene.law, adaptiveSettings());
    run.setup(false);
    dem::RunFileWriter writer(path, params, dem::RunFileMetadata{}, run.particles(), run.box());
    std::vector<double> recorded_skins;
    for (int k = 0; k < 6; ++k) {
        run.advance(97);
        writer.appendCheckpoint(dem::checkpointOf(run, params));
        recorded_skins.push_back(run.neighborList().skin());
    }
    writer.commit(false);
    EXPECT_LT(*std::min_element(recorded_skins.begin(), recorded_skins.end()), 0.3);

    const dem::RunFileReader file(path);
    for (std::size_t k = 0; k + 1 < recorded_skins.size(); ++k) {
        SCOPED_TRACE(testing::Message() << "checkpoint " << k);
        const dem::Checkpoint from = file.checkpoint(k);
        ASSERT_TRUE(from.neighbor_list.has_value());
        EXPECT_EQ(from.neighbor_list->skin, recorded_skins[k]);
        dem::Simulation restored(from.particles, from.box, scene.law, adaptiveSettings());
        restored.restoreNeighborList(*from.neighbor_list);
        restored.importHistory(from.contacts);
        EXPECT_EQ(restored.neighborList().skin(), recorded_skins[k]);
        restored.advance(97);
        const dem::Checkpoint to = file.checkpoint(k + 1);
        EXPECT_EQ(restored.neighborList().skin(), recorded_skins[k + 1]);
        EXPECT_EQ(demtest::firstDifference(restored.particles(), to.particles), "");
        EXPECT_EQ(demtest::firstSpringDifference(restored.exportHistory(), to.contacts), "");
    }
    std::remove(path.c_str());
}

} // namespace
