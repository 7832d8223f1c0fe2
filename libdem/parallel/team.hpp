#pragma once
// What the threads of one OpenMP team need to run many time steps inside one parallel region:
// the static split of the work, and a barrier that costs one cache-line exchange. An OpenMP
// region costs about ten such exchanges (2.9 us against 0.3 us for this barrier on a 2-vCPU
// EPYC VM, where a line takes 250 ns to cross), which at N = 8192 was a tenth of a step.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace dem::parallel {

/// [begin, end): thread t's share of `count` items split over `team` threads as OpenMP's
/// schedule(static) splits them (contiguous, sizes differing by at most one).
struct Range {
    std::size_t begin = 0, end = 0;
};
inline Range staticRange(std::size_t count, int t, int team) {
    const std::size_t q = count / static_cast<std::size_t>(team);
    const std::size_t r = count % static_cast<std::size_t>(team);
    const std::size_t u = static_cast<std::size_t>(t);
    const std::size_t begin = u * q + (u < r ? u : r);
    return {begin, begin + q + (u < r ? 1 : 0)};
}

/// Particles stay with the thread that evaluates their forces: thread t's share of the blocks of
/// `block` particles (the pair kernel's blocks), as particles [begin, end) of `count`.
inline Range blockParticles(std::size_t count, int t, int team, std::size_t block) {
    const Range blocks = staticRange((count + block - 1) / block, t, team);
    return {std::min(count, blocks.begin * block), std::min(count, blocks.end * block)};
}

/// A barrier for a fixed team, each thread named by its number. Each arrival publishes the
/// thread's own epoch (its own cache line) and waits until every other thread's has reached it:
/// what a thread wrote before arriving is visible to all after (release, acquire). A waiter spins
/// briefly, then sleeps on the epoch (std::atomic wait), so an oversubscribed machine is not
/// starved by spinning threads.
class TeamBarrier {
public:
    /// For teams of up to `capacity` threads; the team is that large until setSize().
    explicit TeamBarrier(int capacity)
        : capacity_(capacity), team_(capacity),
          epochs_(std::make_unique<PaddedEpoch[]>(static_cast<std::size_t>(capacity))) {}

    /// The team that will use it (OpenMP may start fewer threads than asked for), before any
    /// arrival; allocates nothing, so a parallel region may call it.
    void setSize(int team) { team_ = team < capacity_ ? team : capacity_; }
    int size() const { return team_; }

    void arriveAndWait(int t) {
        std::atomic<std::uint64_t>& mine = epochs_[static_cast<std::size_t>(t)].value;
        const std::uint64_t epoch = mine.load(std::memory_order_relaxed) + 1;
        mine.store(epoch, std::memory_order_release);
        mine.notify_all(); // no system call unless someone sleeps on it
        for (int u = 0; u < team_; ++u)
            if (u != t) waitFor(epochs_[static_cast<std::size_t>(u)].value, epoch);
    }

private:
    struct alignas(64) PaddedEpoch {
        std::atomic<std::uint64_t> value{0};
    };
    static void waitFor(std::atomic<std::uint64_t>& other, std::uint64_t epoch) {
        constexpr int kSpins = 4096; // ~70 us at 18 ns a pause: longer than a step's imbalance
        for (int spin = 0; spin < kSpins; ++spin) {
            if (other.load(std::memory_order_acquire) >= epoch) return;
#if defined(__x86_64__) || defined(__i386__)
            _mm_pause();
#endif
        }
        for (std::uint64_t seen = other.load(std::memory_order_acquire); seen < epoch;
             seen = other.load(std::memory_order_acquire))
            other.wait(seen, std::memory_order_acquire);
    }

    int capacity_;
    int team_;
    std::unique_ptr<PaddedEpoch[]> epochs_;
};

} // namespace dem::parallel
