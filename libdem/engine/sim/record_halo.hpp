#pragma once
// The seams between the threads of a team. A thread's blocks read a few records from the other
// threads' ranges (the particles along the seams). Read where their owners write them, each such
// record's line would cross the cores twice a step, and the owner's drift would wait for every
// line it writes back: where the cores are far apart, two threads then drift half the particles
// no faster than one thread drifts all of them. Instead each owner packs what the others import
// into a buffer after its drift, and each reader copies its imports from there into a halo of its
// own beyond the kernel positions, which its list entries point at while the team runs: no thread
// then reads a line another thread writes, except the packed buffers. The owner packs with
// non-temporal stores (pack()): they gain where the cores are far apart and lose a little where
// they are close, and the far placement is the one that decides what a second thread gains
// (journal: docs/notes/2026-12-code-comment-figures.md).
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/parallel/team.hpp"
#include "libdem/engine/simd/lanes.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace dem::parallel {

/// What each thread of a team imports from the others' ranges, the buffers it crosses through,
/// and the halo it lands in. Per region of team steps:
///   listImports (each thread, its own entry), barrier, place (one thread), barrier,
///   redirect (each), then per step: drift, pack, barrier, unpack, kernel; finally restore (each).
/// Two buffers per reader, used on alternate steps, so that an owner may pack step k + 1 while a
/// slower reader still unpacks step k: one barrier per step separates them.
class RecordHalo {
public:
    explicit RecordHalo(int capacity) : readers_(static_cast<std::size_t>(capacity)) {}

    int capacity() const { return static_cast<int>(readers_.size()); }

    /// Thread `reader`'s imports: the particles outside `ranges[reader]` (the team's particle
    /// ranges, in thread order) that the list entries of its `blocks` read. Kept, and not made
    /// again, while the list's build and the ranges stay those of the last call.
    void listImports(int reader, const NeighborList& list, Range blocks,
                     const std::vector<Range>& ranges) {
        Reader& r = readers_[static_cast<std::size_t>(reader)];
        if (r.build == list.buildCount() && r.ranges == ranges) return;
        const Range own = ranges[static_cast<std::size_t>(reader)];
        const std::uint32_t* neighbor = list.slotNeighbors();
        r.imports.clear();
        r.entries.clear();
        for (std::size_t b = blocks.begin; b < blocks.end; ++b) {
            // Most blocks read only their own thread's records: a restart after a rebalance
            // then lists a thread's imports from the blocks along its seams alone instead of a
            // scan of all its entries.
            const NeighborList::Span span = list.blockNeighborSpan(b);
            if (span.lowest >= own.begin && span.highest < own.end) continue;
            const std::uint32_t first = list.blockStart(b);
            const std::uint32_t end = first + list.blockSlots(b) * simd::kLanes;
            for (std::uint32_t e = first; e < end; ++e)
                if (neighbor[e] < own.begin || neighbor[e] >= own.end) {
                    r.imports.push_back(neighbor[e]);
                    r.entries.push_back({e, neighbor[e]});
                }
        }
        std::sort(r.imports.begin(), r.imports.end());
        r.imports.erase(std::unique(r.imports.begin(), r.imports.end()), r.imports.end());
        for (Entry& entry : r.entries) // from the particle to its place among the imports
            entry.import = static_cast<std::uint32_t>(
                std::lower_bound(r.imports.begin(), r.imports.end(), entry.import) -
                r.imports.begin());
        r.from.assign(ranges.size() + 1, 0);
        for (std::size_t t = 0; t < ranges.size(); ++t)
            r.from[t + 1] = static_cast<std::size_t>(
                std::lower_bound(r.imports.begin(), r.imports.end(), ranges[t].end) -
                r.imports.begin());
        for (auto& inbox : r.inbox)
            inbox.resize(r.imports.size());
        r.build = list.buildCount();
        r.ranges = ranges;
    }

    /// The halos of a `team` of threads, one after the other from kernel position `first` (the
    /// end of the kernel positions); returns the end of the last.
    std::size_t place(int team, std::size_t first) {
        for (int u = 0; u < team; ++u) {
            readers_[static_cast<std::size_t>(u)].halo = first;
            first += readers_[static_cast<std::size_t>(u)].imports.size();
        }
        return first;
    }

    /// Points thread `u`'s import entries at its halo (restore() points them back).
    void redirect(int u, NeighborList& list) const {
        const Reader& r = readers_[static_cast<std::size_t>(u)];
        for (const Entry& entry : r.entries)
            list.redirectEntry(entry.e, static_cast<std::uint32_t>(r.halo + entry.import));
    }
    void restore(int u, NeighborList& list) const {
        const Reader& r = readers_[static_cast<std::size_t>(u)];
        for (const Entry& entry : r.entries)
            list.redirectEntry(entry.e, r.imports[entry.import]);
    }

    /// Owner `t` writes what every other thread of the `team` imports from its `records`, with
    /// non-temporal stores: the buffer's lines were last read by their reader, on the other core,
    /// and a plain store would first wait for that copy to be invalidated, line by line.
    void pack(int t, const simd::ParticleRecord* records, int team, unsigned parity) {
        for (int u = 0; u < team; ++u) {
            if (u == t) continue;
            Reader& r = readers_[static_cast<std::size_t>(u)];
            simd::ParticleRecord* inbox = r.inbox[parity & 1u].data();
            const std::size_t end = r.from[static_cast<std::size_t>(t) + 1];
            for (std::size_t k = r.from[static_cast<std::size_t>(t)]; k < end; ++k)
                streamRecord(records[r.imports[k]], inbox[k]);
        }
        streamFence(); // the stores are complete before the team's barrier publishes them
    }

    /// Reader `u` copies its imports into its halo in `records`.
    void unpack(int u, simd::ParticleRecord* records, unsigned parity) const {
        const Reader& r = readers_[static_cast<std::size_t>(u)];
        if (r.imports.empty()) return;
        std::memcpy(static_cast<void*>(records + r.halo), r.inbox[parity & 1u].data(),
                    r.imports.size() * sizeof(simd::ParticleRecord));
    }

    std::size_t importCount(int u) const {
        return readers_[static_cast<std::size_t>(u)].imports.size();
    }

private:
    /// dst = src, one whole line, bypassing the caches where the instruction set allows.
    static void streamRecord(const simd::ParticleRecord& src, simd::ParticleRecord& dst) {
#if defined(__AVX512F__)
        _mm512_stream_pd(reinterpret_cast<double*>(&dst),
                         _mm512_load_pd(reinterpret_cast<const double*>(&src)));
#elif defined(__SSE2__)
        const double* from = reinterpret_cast<const double*>(&src);
        double* to = reinterpret_cast<double*>(&dst);
        for (int q = 0; q < 8; q += 2)
            _mm_stream_pd(to + q, _mm_load_pd(from + q));
#else
        dst = src;
#endif
    }
    /// Non-temporal stores are weakly ordered: the barrier's release does not cover them.
    static void streamFence() {
#if defined(__SSE2__)
        _mm_sfence();
#endif
    }
    struct Entry {
        std::uint32_t e;      ///< list entry
        std::uint32_t import; ///< its place among the imports
    };
    struct Reader {
        std::vector<std::uint32_t> imports; ///< sorted kernel positions
        std::vector<Entry> entries;         ///< the list entries that read them
        /// imports [from[t], from[t + 1]) lie in thread t's range
        std::vector<std::size_t> from;
        std::vector<simd::ParticleRecord> inbox[2]; ///< imports' records, in imports' order
        std::size_t halo = 0;                       ///< kernel position of the first import
        std::int64_t build = -1;                    ///< listed for this build of the list
        std::vector<Range> ranges;                  ///< and these ranges
    };
    std::vector<Reader> readers_;
};

} // namespace dem::parallel
