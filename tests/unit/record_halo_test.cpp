// The halo between the threads of a team (sim/record_halo.hpp): each thread imports exactly
// the records outside its range that its blocks' list entries read, those entries point at its
// own copies while the team runs, the copies carry the owners' bits, and the list is put back as
// it was. Played here by one thread for a team of three, each thread's part in turn.
#include "dem_test_support.hpp"

#include "libdem/engine/contact/force_field.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/sim/record_halo.hpp"
#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <vector>

namespace {

constexpr int kTeam = 3;

struct Listed {
    dem::Particles particles;
    dem::LeesEdwardsBox box{1.0, 1.0, 0.0, 1.0};
    dem::NeighborList list{1.4, 0.3, false};
    std::vector<dem::simd::ParticleRecord> records;
};

void listRandomState(Listed& s) {
    constexpr double kRatio = 1.4;
    const double length = dem::boxLengthFor(500, 0.8, kRatio);
    s.particles = dem::placeRandomly(500, length, kRatio, 11);
    s.box = dem::LeesEdwardsBox(length, length, 0.01, 1e-3);
    s.box.setReference(0, 0.3 * length, 0.0); // images across the sheared boundary too
    s.list.build(s.particles, s.box);
    dem::gatherRecords(s.particles, s.list, s.records);
}

bool sameRecord(const dem::simd::ParticleRecord& a, const dem::simd::ParticleRecord& b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

// Guards the halo's whole cycle: imports listed against a brute-force scan, redirected entries
// that read the owners' bits through the packed buffers, and the list restored entry for entry.
TEST(UnitRecordHalo, ThreadsReadTheOwnersBitsThroughTheirHalosAndTheListIsPutBack) {
    Listed s;
    listRandomState(s);
    const std::size_t positions = s.records.size();
    const std::size_t blocks = s.list.blockCount();
    // A lopsided split, so that every thread has a different share and two seams.
    const dem::parallel::ThreadShares shares(kTeam, {0.5, 0.2, 0.3});
    std::vector<dem::parallel::Range> ranges(kTeam), thread_blocks(kTeam);
    for (int t = 0; t < kTeam; ++t) {
        thread_blocks[t] = shares.items(blocks, t);
        ranges[t] =
            dem::parallel::particlesOfBlocks(thread_blocks[t], positions, dem::simd::kLanes);
    }
    const std::vector<std::uint32_t> table(s.list.slotNeighbors(),
                                           s.list.slotNeighbors() + s.list.tableSize());

    dem::parallel::RecordHalo halo(kTeam);
    for (int t = 0; t < kTeam; ++t)
        halo.listImports(t, s.list, thread_blocks[t], ranges);
    s.records.resize(halo.place(kTeam, positions));
    for (int t = 0; t < kTeam; ++t) {
        std::set<std::uint32_t> remote; // brute force: every entry of its blocks
        for (std::size_t b = thread_blocks[t].begin; b < thread_blocks[t].end; ++b)
            for (std::uint32_t e = s.list.blockStart(b);
                 e < s.list.blockStart(b) + s.list.blockSlots(b) * dem::simd::kLanes; ++e)
                if (table[e] < ranges[t].begin || table[e] >= ranges[t].end)
                    remote.insert(table[e]);
        EXPECT_EQ(halo.importCount(t), remote.size()) << "thread " << t;
        EXPECT_GT(remote.size(), 0u) << "thread " << t << " should have seams";
    }
    for (int t = 0; t < kTeam; ++t)
        halo.redirect(t, s.list);
    // The owners pack (their records as drifted: here, changed), then the readers unpack.
    for (std::size_t k = 0; k < positions; ++k)
        s.records[k].x += 1e-3 * static_cast<double>(k);
    for (int t = 0; t < kTeam; ++t)
        halo.pack(t, s.records.data(), kTeam, 1);
    for (int t = 0; t < kTeam; ++t)
        halo.unpack(t, s.records.data(), 1);
    for (int t = 0; t < kTeam; ++t)
        for (std::size_t b = thread_blocks[t].begin; b < thread_blocks[t].end; ++b)
            for (std::uint32_t e = s.list.blockStart(b);
                 e < s.list.blockStart(b) + s.list.blockSlots(b) * dem::simd::kLanes; ++e) {
                const std::uint32_t now = s.list.slotNeighbors()[e];
                const bool own = table[e] >= ranges[t].begin && table[e] < ranges[t].end;
                if (own) {
                    ASSERT_EQ(now, table[e]) << "an entry inside the thread's range moved";
                } else {
                    ASSERT_GE(now, positions) << "entry " << e << " still reads thread memory";
                    ASSERT_TRUE(sameRecord(s.records[now], s.records[table[e]]))
                        << "entry " << e << " of thread " << t << " reads other bits";
                }
            }
    for (int t = 0; t < kTeam; ++t)
        halo.restore(t, s.list);
    EXPECT_TRUE(std::equal(table.begin(), table.end(), s.list.slotNeighbors()));
}

// Guards that the imports are kept while list and split stay, and listed again when either moves.
TEST(UnitRecordHalo, ImportsFollowTheSplit) {
    Listed s;
    listRandomState(s);
    const std::size_t positions = s.records.size();
    const std::size_t blocks = s.list.blockCount();
    dem::parallel::RecordHalo halo(2);
    auto importsFor = [&](double first_share) {
        const dem::parallel::ThreadShares shares(2, {first_share, 1.0 - first_share});
        const std::vector<dem::parallel::Range> ranges = {
            dem::parallel::particlesOfBlocks(shares.items(blocks, 0), positions, dem::simd::kLanes),
            dem::parallel::particlesOfBlocks(shares.items(blocks, 1), positions,
                                             dem::simd::kLanes)};
        halo.listImports(0, s.list, shares.items(blocks, 0), ranges);
        return halo.importCount(0);
    };
    const std::size_t half = importsFor(0.5);
    EXPECT_EQ(importsFor(0.5), half);
    // Thread 0 with a sliver of the box: its imports are those of the sliver's blocks.
    const std::size_t sliver = importsFor(0.05);
    std::set<std::uint32_t> remote;
    const dem::parallel::ThreadShares shares(2, {0.05, 0.95});
    const auto own =
        dem::parallel::particlesOfBlocks(shares.items(blocks, 0), positions, dem::simd::kLanes);
    for (std::size_t b = 0; b < shares.items(blocks, 0).end; ++b)
        for (std::uint32_t e = s.list.blockStart(b);
             e < s.list.blockStart(b) + s.list.blockSlots(b) * dem::simd::kLanes; ++e)
            if (s.list.slotNeighbors()[e] >= own.end) remote.insert(s.list.slotNeighbors()[e]);
    EXPECT_EQ(sliver, remote.size());
    EXPECT_NE(sliver, half);
}

} // namespace
