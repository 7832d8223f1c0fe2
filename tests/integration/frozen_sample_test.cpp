// The frozen sample of schema 1.0 (tests/data/run-schema-1.0.h5, made once by
// tests/data/make-frozen-sample.sh) must be readable by every later dem2d: frames, observables,
// checkpoints, events and parameters, and its checkpoints must still restart.
#include "dem_test_support.hpp"

#include "libdem/engine/sim/simulation.hpp"
#include "libdem/format/run_file.hpp"
#include "libdem/protocol/preparation.hpp"
#include "libdem/protocol/run_start.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace {

const std::string kSample = std::string(DEM_TEST_DATA_DIR) + "/run-schema-1.0.h5";

/// Restores checkpoint `from` (with its neighbour-list record when `restore_list`), steps to
/// checkpoint `to`, and returns the largest difference in x and vx from the stored state.
double continuationError(const dem::RunFileReader& file, std::size_t from_index,
                         std::size_t to_index, bool restore_list) {
    const dem::Checkpoint from = file.checkpoint(from_index), to = file.checkpoint(to_index);
    dem::SimulationSettings settings;
    settings.skin = to.parameters.skin;
    dem::LeesEdwardsBox box = to.box;
    box.setStep(from.step);
    dem::Simulation sim(from.particles, box, to.parameters.contact, settings);
    if (restore_list) sim.restoreNeighborList(*from.neighbor_list);
    sim.importHistory(from.contacts);
    while (sim.stepCount() < to.step)
        sim.step(false);
    double worst = 0.0;
    for (std::size_t i = 0; i < to.particles.size(); ++i) {
        worst = std::max(worst, std::abs(sim.particles().x[i] - to.particles.x[i]));
        worst = std::max(worst, std::abs(sim.particles().vx[i] - to.particles.vx[i]));
    }
    return worst;
}

// Guards: the header of a 1.0 file is accepted and reports its version.
TEST(IntegrationFrozenSample, ReadsSchemaVersionAndLayout) {
    dem::RunFileReader file(kSample);
    EXPECT_EQ(file.version().major, 1);
    EXPECT_EQ(file.version().minor, 0);
    EXPECT_EQ(file.frameSteps(), (std::vector<std::int64_t>{0, 50, 100, 150}));
    EXPECT_EQ(file.checkpointSteps(), (std::vector<std::int64_t>{0, 50, 100, 150}));
    EXPECT_EQ(file.observableSteps("shear_stress"),
              (std::vector<std::int64_t>{0, 25, 50, 75, 100, 125, 150}));
    const auto params = file.parameters();
    EXPECT_EQ(std::get<std::int64_t>(params.at("N")), 32);
    EXPECT_DOUBLE_EQ(std::get<double>(params.at("attraction")), 1e-3);
}

// Guards: stored numbers read back exactly (values recorded when the sample was made).
TEST(IntegrationFrozenSample, ReadsStoredValuesExactly) {
    dem::RunFileReader file(kSample);
    const dem::Frame last = file.frame(3);
    ASSERT_EQ(last.particles.size(), 32u);
    EXPECT_EQ(last.particles.id.front(), 1);
    EXPECT_EQ(last.particles.x.front(), 0.8094074679970337);
    EXPECT_EQ(last.particles.vy.front(), 0.00017623419306287528);
    EXPECT_EQ(file.observable("shear_stress").back(), 0.0012141687701503095);
    EXPECT_NEAR(last.offset, 0.01 * last.ly * 150 * 2.5e-3, 1e-15);
}

// Guards: the event log of a run with one restart reads in order.
TEST(IntegrationFrozenSample, ReadsEventLog) {
    dem::RunFileReader file(kSample);
    std::vector<std::string> kinds;
    for (const dem::Event& e : file.events())
        kinds.push_back(e.kind);
    const std::vector<std::string> expected = {
        "created",   "prepared",          "snapshot", "shear-started", "checkpoint",
        "snapshot",  "checkpoint",        "snapshot", "checkpoint",    "stopped",
        "restarted", "parameter-changed", "snapshot", "checkpoint",    "stopped"};
    EXPECT_EQ(kinds, expected);
}

// Guards: a checkpoint of the sample restores and continues to the next one (to round-off, so
// that later, differently ordered arithmetic still passes; bitwise replay is --verify's job).
TEST(IntegrationFrozenSample, CheckpointRestoresAndContinues) {
    dem::RunFileReader file(kSample);
    EXPECT_EQ(file.checkpoint(2).contacts.size(), 47u);
    EXPECT_LT(continuationError(file, 2, 3, false), 1e-12);
}

} // namespace

namespace {

const std::string kSample11 = std::string(DEM_TEST_DATA_DIR) + "/run-schema-1.1.h5";

// Guards: the 1.1 sample reads, with the neighbour-list record of every checkpoint; a 1.0
// checkpoint has none (the documented default).
TEST(IntegrationFrozenSample, ReadsSchema11NeighborListRecords) {
    dem::RunFileReader v10(kSample);
    EXPECT_FALSE(v10.checkpoint(2).neighbor_list.has_value());
    dem::RunFileReader file(kSample11);
    EXPECT_EQ(file.version().major, 1);
    EXPECT_EQ(file.version().minor, 1);
    ASSERT_EQ(file.checkpointSteps(), (std::vector<std::int64_t>{0, 50, 100, 150}));
    for (std::size_t k = 0; k < file.checkpointSteps().size(); ++k) {
        const dem::Checkpoint c = file.checkpoint(k);
        ASSERT_TRUE(c.neighbor_list.has_value()) << "checkpoint " << k;
        const dem::NeighborList::BuildRecord& r = *c.neighbor_list;
        EXPECT_LE(r.step, c.step);
        EXPECT_GE(r.step, 0);
        ASSERT_EQ(r.x.size(), c.particles.size());
        for (std::size_t i = 0; i < r.x.size(); ++i) {
            // The displacement since the build is within the skin (the list was valid).
            const double dx = c.particles.x[i] - r.ref_x[i], dy = c.particles.y[i] - r.ref_y[i];
            EXPECT_LT(2.0 * std::sqrt(dx * dx + dy * dy), c.parameters.skin);
        }
        EXPECT_TRUE(r.sheared_ref_x.empty()) << "1.1 has no sheared-frame references";
    }
}

// Guards: a 1.1 checkpoint continues to the next checkpoint (to round-off) on the list that its
// record's want of sheared-frame references makes restore() build afresh.
TEST(IntegrationFrozenSample, Schema11CheckpointContinuesOnAFreshList) {
    dem::RunFileReader file(kSample11);
    EXPECT_LT(continuationError(file, 2, 3, true), 1e-12);
}

const std::string kSample12 = std::string(DEM_TEST_DATA_DIR) + "/run-schema-1.2.h5";

// Guards: the 1.2 sample reads, with the sheared-frame references of every checkpoint, which put
// the checkpoint within the skin criterion of sheared_displacement.hpp; its checkpoints restore
// their lists and continue (to round-off for later versions' arithmetic; this version's replay
// is bitwise, see --verify).
TEST(IntegrationFrozenSample, ReadsSchema12ShearedFrameReferencesAndContinues) {
    dem::RunFileReader file(kSample12);
    EXPECT_EQ(file.version().major, 1);
    EXPECT_EQ(file.version().minor, 2);
    ASSERT_EQ(file.checkpointSteps(), (std::vector<std::int64_t>{0, 50, 100, 150}));
    for (std::size_t k = 0; k < file.checkpointSteps().size(); ++k) {
        const dem::Checkpoint c = file.checkpoint(k);
        ASSERT_TRUE(c.neighbor_list.has_value()) << "checkpoint " << k;
        const dem::NeighborList::BuildRecord& r = *c.neighbor_list;
        ASSERT_EQ(r.sheared_ref_x.size(), c.particles.size());
        const double e = c.box.strain() - r.strain;
        dem::DisplacementSpread spread;
        for (std::size_t i = 0; i < r.x.size(); ++i)
            spread.include(dem::shearedDisplacementX(c.particles.x[i], c.particles.y[i],
                                                     r.sheared_ref_x[i], e),
                           c.particles.y[i] - r.ref_y[i]);
        EXPECT_LT(spread.diameter(), c.parameters.skin) << "checkpoint " << k;
        if (k == 0) {
            EXPECT_EQ(spread.diameter(), 0.0) << "references at the build";
        }
        EXPECT_EQ(r.skin, 0.0) << "a 1.2 file records no skin: restores keep /parameters@skin";
    }
    EXPECT_LT(continuationError(file, 2, 3, true), 1e-12);
}

const std::string kSample13 = std::string(DEM_TEST_DATA_DIR) + "/run-schema-1.3.h5";

// Guards: the 1.3 sample reads, with the skin of every checkpoint's list (a system of 32 disks:
// the scene's skin, 0.3); its checkpoints restore their lists and continue.
TEST(IntegrationFrozenSample, ReadsSchema13ListSkinsAndContinues) {
    dem::RunFileReader file(kSample13);
    EXPECT_EQ(file.version().major, 1);
    EXPECT_EQ(file.version().minor, 3);
    ASSERT_EQ(file.checkpointSteps(), (std::vector<std::int64_t>{0, 50, 100, 150}));
    for (std::size_t k = 0; k < file.checkpointSteps().size(); ++k) {
        const dem::Checkpoint c = file.checkpoint(k);
        ASSERT_TRUE(c.neighbor_list.has_value()) << "checkpoint " << k;
        EXPECT_EQ(c.neighbor_list->skin, 0.3) << "checkpoint " << k;
        EXPECT_EQ(c.neighbor_list->skin, c.parameters.skin) << "checkpoint " << k;
    }
    EXPECT_LT(continuationError(file, 1, 3, true), 1e-12);
}

const std::string kSample14 = std::string(DEM_TEST_DATA_DIR) + "/run-schema-1.4.h5";

// Guards: the 1.4 sample (a preparation stopped by SIGTERM, then continued by --restart) reads,
// with its relaxation checkpoint in /preparation (the placement's numbering); continuing the
// relaxation from it reaches the very prepared state the run's first checkpoint stores, and the
// run's own checkpoints continue as in every older sample.
TEST(IntegrationFrozenSample, ReadsSchema14PreparationAndContinuesIt) {
    dem::RunFileReader file(kSample14);
    EXPECT_EQ(file.version().minor, 4);
    ASSERT_TRUE(file.hasRun());
    ASSERT_EQ(file.preparationCheckpointCount(), 1u);
    ASSERT_EQ(file.checkpointSteps(), (std::vector<std::int64_t>{0, 50, 100, 150}));
    const dem::Checkpoint relax = file.preparationCheckpoint(0);
    const dem::Checkpoint first = file.checkpoint(0);
    ASSERT_TRUE(relax.neighbor_list.has_value());
    EXPECT_GT(relax.step, 0);
    EXPECT_EQ(relax.box.shearRate(), 0.0);
    const auto stored = file.parameters();
    const auto relaxed_steps = std::get<std::int64_t>(stored.at("prepared-relaxation-steps"));
    EXPECT_LT(relax.step, relaxed_steps);

    const dem::PreparationSettings s = dem::preparationSettingsOf(relax.parameters);
    dem::Relaxation relaxation(s, relax.parameters.contact, relax.particles, relax.box,
                               relax.contacts, &*relax.neighbor_list, relax.step);
    ASSERT_TRUE(relaxation.run({}));
    EXPECT_EQ(relaxation.step(), relaxed_steps);
    const dem::PreparedState prepared = relaxation.finish();
    ASSERT_EQ(prepared.particles.size(), first.particles.size());
    for (std::size_t i = 0; i < prepared.particles.size(); ++i) {
        ASSERT_EQ(prepared.particles.id[i], first.particles.id[i]);
        ASSERT_TRUE(demtest::sameBits(prepared.particles.x[i], first.particles.x[i])) << i;
        ASSERT_TRUE(demtest::sameBits(prepared.particles.y[i], first.particles.y[i])) << i;
    }
    EXPECT_LT(continuationError(file, 1, 3, true), 1e-12);
}

} // namespace

namespace {

const std::string kSample15 = std::string(DEM_TEST_DATA_DIR) + "/run-schema-1.5.h5";

// Guards: the 1.5 sample's frames (by frame-interval and by frame-strain) carry their pairs, the
// pairs of the frame at step 80 are what a replay from the checkpoint at step 50 samples there,
// bit for bit; a 1.4 file has none, and says so.
TEST(IntegrationFrozenSample, ReadsSchema15FramePairsAsAReplaySamplesThem) {
    dem::RunFileReader file(kSample15);
    EXPECT_EQ(file.version().minor, 5);
    ASSERT_TRUE(file.hasPairs());
    ASSERT_EQ(file.frameSteps(), (std::vector<std::int64_t>{0, 40, 50, 80, 100, 120, 150}));
    const dem::Frame stored = file.frame(3);
    ASSERT_TRUE(stored.pairs.has_value());
    std::size_t shell = 0;
    for (const dem::FramePair& p : *stored.pairs)
        shell += p.normal_conservative <= 0.0;
    EXPECT_GT(shell, 0u) << "the sample should hold pairs of the attractive shell";

    const dem::Checkpoint from = file.checkpoint(1), to = file.checkpoint(2);
    ASSERT_EQ(from.step, 50);
    dem::SimulationSettings settings;
    settings.skin = to.parameters.skin;
    dem::LeesEdwardsBox box = to.box;
    box.setStep(from.step);
    dem::Simulation sim(from.particles, box, to.parameters.contact, settings);
    sim.restoreNeighborList(*from.neighbor_list);
    sim.importHistory(from.contacts);
    while (sim.stepCount() < 79)
        sim.step(false);
    sim.recordPairs(true);
    sim.step(true);
    ASSERT_TRUE(sim.pairs().has_value());
    ASSERT_EQ(sim.pairs()->size(), stored.pairs->size());
    for (std::size_t k = 0; k < stored.pairs->size(); ++k) {
        const dem::FramePair &a = (*sim.pairs())[k], &b = (*stored.pairs)[k];
        ASSERT_EQ(a.id_i, b.id_i) << k;
        ASSERT_EQ(a.id_j, b.id_j) << k;
        EXPECT_TRUE(demtest::sameBits(a.normal_conservative, b.normal_conservative)) << k;
        EXPECT_TRUE(demtest::sameBits(a.normal_dissipative, b.normal_dissipative)) << k;
        EXPECT_TRUE(demtest::sameBits(a.tangential_x, b.tangential_x)) << k;
        EXPECT_TRUE(demtest::sameBits(a.tangential_y, b.tangential_y)) << k;
    }

    dem::RunFileReader older(kSample14);
    EXPECT_FALSE(older.hasPairs());
    EXPECT_FALSE(older.frame(0).pairs.has_value());
}

} // namespace

namespace {

const std::string kSample16 = std::string(DEM_TEST_DATA_DIR) + "/run-schema-1.6.h5";

// Guards: the 1.6 sample stores shear-start = affine and its frame 0 holds the affine spin; the
// 1.5 sample, written before the key, reads as rest (the documented default, how it started).
TEST(IntegrationFrozenSample, ReadsSchema16ShearStartAndDefaultsOlderFilesToRest) {
    dem::RunFileReader file(kSample16);
    EXPECT_EQ(file.version().minor, 6);
    const dem::Checkpoint first = file.checkpoint(0);
    EXPECT_EQ(first.parameters.shear_start, "affine");
    EXPECT_EQ(std::get<std::string>(file.parameters().at("shear-start")), "affine");
    const dem::Frame f0 = file.frame(0);
    const double rate = first.box.shearRate();
    for (double w : f0.particles.omega)
        ASSERT_EQ(w, -0.5 * rate);
    dem::RunFileReader older(kSample15);
    EXPECT_EQ(older.checkpoint(0).parameters.shear_start, "rest");
    EXPECT_EQ(older.parameters().count("shear-start"), 0u);
}

} // namespace
