#pragma once
// What the threads of one OpenMP team need to run many time steps inside one parallel region:
// the static split of the work, a split that follows the threads' measured speeds, and a barrier
// that costs one cache-line exchange. Entering and leaving an OpenMP region costs many such
// exchanges, a share of a step that shows in a system that fits in the caches; one region for a
// run of steps, with this barrier once a step, keeps that share small (journal:
// docs/notes/2026-12-code-comment-figures.md).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include <sched.h>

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

/// The particles of blocks [blocks.begin, blocks.end) of `block` particles, of `count`.
inline Range particlesOfBlocks(Range blocks, std::size_t count, std::size_t block) {
    return {std::min(count, blocks.begin * block), std::min(count, blocks.end * block)};
}

/// Particles stay with the thread that evaluates their forces: thread t's share of the blocks of
/// `block` particles (the pair kernel's blocks), as particles [begin, end) of `count`.
inline Range blockParticles(std::size_t count, int t, int team, std::size_t block) {
    return particlesOfBlocks(staticRange((count + block - 1) / block, t, team), count, block);
}

inline bool operator==(Range a, Range b) {
    return a.begin == b.begin && a.end == b.end;
}

/// Each thread's share of the work as a fraction, turned into contiguous ranges of items, and
/// moved towards the threads' measured speeds: on a shared machine one core may run slower than
/// the other for a while (a neighbour's load, a lower clock), and a static split then makes the
/// fast thread wait at every barrier. Every thread of a team holds an identical copy and updates
/// it with identical inputs, so all agree on the ranges without exchanging them.
class ThreadShares {
public:
    /// `fractions`: one per thread, positive (normalised here); empty: equal shares.
    ThreadShares(int team, std::vector<double> fractions) : fractions_(std::move(fractions)) {
        if (fractions_.size() != static_cast<std::size_t>(team))
            fractions_.assign(static_cast<std::size_t>(team), 1.0);
        normalise();
    }
    const std::vector<double>& fractions() const { return fractions_; }

    /// Thread t's items of `count`: [round(count F_t), round(count F_{t+1})), F the running sum.
    Range items(std::size_t count, int t) const {
        return {boundary(count, t), boundary(count, t + 1)};
    }

    /// Busy times closer than this (the slowest over the fastest, less one) are balanced.
    static constexpr double kTolerance = 0.03;
    /// The thread that was busy longest, when it took more than kTolerance longer than the
    /// fastest and every thread measured some time; -1 otherwise.
    static int slowerBeyondTolerance(const std::vector<double>& busy) {
        if (busy.empty()) return -1;
        const auto slowest = std::max_element(busy.begin(), busy.end());
        const double fastest = *std::min_element(busy.begin(), busy.end());
        if (!(fastest > 0.0) || *slowest <= (1.0 + kTolerance) * fastest) return -1;
        return static_cast<int>(slowest - busy.begin());
    }

    /// After the threads were busy `busy[u]` seconds on their items of `count`: when the slowest
    /// took more than kTolerance longer than the fastest, move each share halfway towards the
    /// thread's speed (items per second). Returns whether any thread's items changed.
    bool rebalance(const std::vector<double>& busy, std::size_t count) {
        // Too few items to move, nothing measured, or within the tolerance: stay.
        if (count < 2 * fractions_.size() || busy.size() != fractions_.size() ||
            slowerBeyondTolerance(busy) < 0)
            return false;
        std::vector<std::size_t> before(fractions_.size() + 1);
        for (std::size_t u = 0; u <= fractions_.size(); ++u)
            before[u] = boundary(count, static_cast<int>(u));
        std::vector<double> speed(fractions_.size());
        double total = 0.0;
        for (std::size_t u = 0; u < fractions_.size(); ++u) {
            // At least one item's worth, so that a thread left with none can come back.
            const double items = std::max(1.0, static_cast<double>(before[u + 1] - before[u]));
            speed[u] = items / busy[u];
            total += speed[u];
        }
        // Halfway, and never below a fifth of an equal share: a thread with almost nothing to
        // do measures mostly its fixed costs, which would make it look fast.
        const double floor = 0.2 / static_cast<double>(fractions_.size());
        for (std::size_t u = 0; u < fractions_.size(); ++u)
            fractions_[u] = std::max(floor, 0.5 * fractions_[u] + 0.5 * speed[u] / total);
        normalise();
        for (std::size_t u = 0; u <= fractions_.size(); ++u)
            if (boundary(count, static_cast<int>(u)) != before[u]) return true;
        return false;
    }

private:
    std::size_t boundary(std::size_t count, int t) const {
        if (t >= static_cast<int>(fractions_.size())) return count;
        double sum = 0.0;
        for (int u = 0; u < t; ++u)
            sum += fractions_[static_cast<std::size_t>(u)];
        const auto b = static_cast<std::size_t>(std::llround(sum * static_cast<double>(count)));
        return std::min(b, count);
    }
    void normalise() {
        double sum = 0.0;
        for (double& f : fractions_) {
            f = f > 0.0 && std::isfinite(f) ? f : 0.0;
            sum += f;
        }
        for (double& f : fractions_)
            f = sum > 0.0 ? f / sum : 1.0 / static_cast<double>(fractions_.size());
    }
    std::vector<double> fractions_;
};

/// The threads' busy times over two windows in a row, so that the split moves only for an
/// imbalance that lasts. On a shared VM a window now and then catches a blip (one thread much
/// slower for a moment), and moving the split halfway towards it leaves the threads unbalanced the
/// other way until the next look: a split that chases blips runs slower than one that stays put.
/// Every thread of a team keeps an identical copy and feeds it identical times.
class SustainedImbalance {
public:
    /// The busy times of the window just ended. Returns them added to those of the window before
    /// when both found the same thread slower beyond ThreadShares::kTolerance (and forgets both);
    /// empty otherwise.
    std::vector<double> confirm(const std::vector<double>& busy) {
        const int slower = ThreadShares::slowerBeyondTolerance(busy);
        if (slower < 0 || last_.size() != busy.size() ||
            ThreadShares::slowerBeyondTolerance(last_) != slower) {
            last_ = slower < 0 ? std::vector<double>{} : busy;
            return {};
        }
        std::vector<double> both = busy;
        for (std::size_t u = 0; u < both.size(); ++u)
            both[u] += last_[u];
        last_.clear();
        return both;
    }

private:
    /// The busy times of the window before, when one thread was slower beyond the tolerance
    /// there; empty otherwise.
    std::vector<double> last_;
};

/// CPUs this process may run on: its affinity mask (what a batch system's cgroup or `taskset`
/// allows), not the machine's count; at least 1.
inline int usableCpus() {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) != 0) return 1;
    return std::max(1, CPU_COUNT(&set));
}

/// A barrier for a fixed team, each thread named by its number. Each arrival publishes the
/// thread's own epoch (its own cache line) and waits until every other thread's has reached it:
/// what a thread wrote before arriving is visible to all after (release, acquire). A waiter spins
/// for at most kSpinSeconds, then sleeps on the epoch (std::atomic wait, a futex), so that a
/// thread waiting for one that has no core gives its core up. A team larger than the CPUs it may
/// use (oversubscribed) does not spin at all: the thread it waits for cannot run while it spins.
class TeamBarrier {
public:
    /// The longest spin before sleeping: longer than a step's usual imbalance between threads,
    /// far shorter than a scheduler's time slice.
    static constexpr double kSpinSeconds = 50e-6;

    /// For teams of up to `capacity` threads; the team is that large until setSize().
    explicit TeamBarrier(int capacity)
        : capacity_(capacity), team_(capacity),
          epochs_(std::make_unique<PaddedEpoch[]>(static_cast<std::size_t>(capacity))) {}

    /// The team that will use it (OpenMP may start fewer threads than asked for), before any
    /// arrival; allocates nothing, so a parallel region may call it. `spin`: whether waiters may
    /// spin before sleeping (false for a team larger than its CPUs).
    void setSize(int team, bool spin = true) {
        team_ = team < capacity_ ? team : capacity_;
        spin_ = spin;
    }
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
    void waitFor(std::atomic<std::uint64_t>& other, std::uint64_t epoch) const {
        if (spin_) {
            // The clock is read once per 64 pauses: a pause takes tens to a hundred cycles,
            // depending on the processor, so a count alone would not bound the time.
            const auto until =
                std::chrono::steady_clock::now() + std::chrono::duration<double>(kSpinSeconds);
            for (int spin = 0;; ++spin) {
                if (other.load(std::memory_order_acquire) >= epoch) return;
#if defined(__x86_64__) || defined(__i386__)
                _mm_pause();
#endif
                if ((spin & 63) == 63 && std::chrono::steady_clock::now() >= until) break;
            }
        }
        for (std::uint64_t seen = other.load(std::memory_order_acquire); seen < epoch;
             seen = other.load(std::memory_order_acquire))
            other.wait(seen, std::memory_order_acquire);
    }

    int capacity_;
    int team_;
    bool spin_ = true;
    std::unique_ptr<PaddedEpoch[]> epochs_;
};

} // namespace dem::parallel
