// dem-bench-machine: what the machine gives two threads at this moment, as context for the
// thread scaling in docs/performance.md. A shared VM may place its two vCPUs on one physical core,
// on two cores of one CCD or on two CCDs, and move them; the same code then scales differently.
//
// Prints: the speed-up of a throughput-bound AVX-512 loop (the pair kernel's kind of work) on two
// threads over one, the same for a latency-bound scalar loop (LAMMPS's kind, which two SMT
// siblings run nearly twice as fast as one), and the time for a cache line to go from one thread
// to the other and back. Usage: dem-bench-machine
//
// With --memory, instead: what one thread waits for a load that depends on the last one (a random
// cycle through working sets of 0.5 to 256 MB: where the time jumps, the caches end), and how fast
// it streams a large array from memory. Context for the scaling table: a system whose per-step
// data outgrows the last cache runs at the memory's pace.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
}

/// Twenty-four independent 8-wide chains, half multiplies and half adds: enough independent work
/// to fill every vector pipe, as the pair kernel's two register halves do. Two threads on two
/// whole cores run it twice as fast as one; two threads sharing one core (SMT siblings) do not.
/// The result keeps the compiler honest.
double vectorWork(long iterations) {
    typedef double Reg __attribute__((vector_size(64)));
    constexpr int kChains = 24;
    Reg chain[kChains];
    for (int c = 0; c < kChains; ++c)
        chain[c] = Reg{} + (1.0 + 1e-3 * c);
    const Reg factor = Reg{} + 0.9999999, offset = Reg{} + 1e-9;
    for (long k = 0; k < iterations; ++k) {
        for (int c = 0; c < kChains / 2; ++c)
            chain[c] = chain[c] * factor;
        for (int c = kChains / 2; c < kChains; ++c)
            chain[c] = chain[c] + offset;
    }
    double sum = 0.0;
    for (const Reg& c : chain)
        for (int l = 0; l < 8; ++l)
            sum += c[l];
    return sum;
}

/// One dependent chain of scalar multiply-adds: latency-bound.
double scalarWork(long iterations) {
    double x = 1.0;
    for (long k = 0; k < 8 * iterations; ++k)
        x = x * 0.999999 + 1e-7;
    return x;
}

/// Seconds for `threads` copies of work(iterations) side by side.
template <class Work> double sideBySide(int threads, Work work, long iterations) {
    std::vector<double> results(static_cast<std::size_t>(threads));
    std::vector<std::thread> team;
    const auto t0 = Clock::now();
    for (int t = 0; t < threads; ++t)
        team.emplace_back([&, t] { results[static_cast<std::size_t>(t)] = work(iterations); });
    for (std::thread& t : team)
        t.join();
    const double elapsed = seconds(t0);
    if (results[0] == 42.0) std::puts(""); // never: the results are used
    return elapsed;
}

/// Two threads' rate over one thread's, the median of `rounds` alternating measurements (the
/// state of a shared VM changes from one moment to the next; the median is the typical one).
template <class Work> double speedUp(Work work, long iterations, int rounds) {
    std::vector<double> ratios;
    for (int r = 0; r < rounds; ++r) {
        const double one = sideBySide(1, work, iterations);
        const double two = sideBySide(2, work, iterations);
        ratios.push_back(2.0 * one / two);
    }
    std::sort(ratios.begin(), ratios.end());
    return ratios[ratios.size() / 2];
}

/// Nanoseconds for a cache line to go to the other thread and back (ping-pong, best of rounds).
double roundTripNs(int rounds) {
    double best = 1e30;
    for (int r = 0; r < rounds; ++r) {
        struct alignas(64) Line { // a line of its own: nothing else on the stack shares it
            std::atomic<long> value{0};
            char padding[64 - sizeof(std::atomic<long>)];
        };
        static Line shared;
        std::atomic<long>& line = shared.value;
        line.store(0);
        constexpr long kWarmUp = 20000, kTrips = 100000; // warm-up: both threads on their vCPUs
        std::thread other([&] {
            for (long k = 1; k <= kWarmUp + kTrips; ++k) {
                while (line.load(std::memory_order_acquire) != 2 * k - 1) {
                }
                line.store(2 * k, std::memory_order_release);
            }
        });
        auto t0 = Clock::now();
        for (long k = 1; k <= kWarmUp + kTrips; ++k) {
            if (k == kWarmUp + 1) t0 = Clock::now();
            line.store(2 * k - 1, std::memory_order_release);
            while (line.load(std::memory_order_acquire) != 2 * k) {
            }
        }
        best = std::min(best, seconds(t0) / kTrips * 1e9);
        other.join();
    }
    return best;
}

/// Nanoseconds per load of a chase through `bytes` of memory, one 64-byte line at a time in a
/// random cycle, so that neither the hardware prefetchers nor the out-of-order core can overlap
/// two loads.
double dependentLoadNs(std::size_t bytes) {
    const std::size_t lines = bytes / 64;
    std::vector<std::uint64_t> next(lines * 8);
    std::vector<std::uint32_t> cycle(lines);
    std::iota(cycle.begin(), cycle.end(), 0u);
    std::shuffle(cycle.begin() + 1, cycle.end(), std::mt19937(7));
    for (std::size_t k = 0; k < lines; ++k)
        next[std::size_t{cycle[k]} * 8] = std::uint64_t{cycle[(k + 1) % lines]} * 8;
    std::uint64_t at = 0;
    for (std::size_t k = 0; k < lines; ++k) // once round: the working set is touched
        at = next[at];
    constexpr long kLoads = 2000000;
    const auto t0 = Clock::now();
    for (long k = 0; k < kLoads; ++k)
        at = next[at];
    const double ns = seconds(t0) / kLoads * 1e9;
    if (at == 1) std::puts(""); // never (offsets are multiples of 8): the chase is used
    return ns;
}

/// GB/s of one thread summing a 256 MB array (eight independent sums), the best of five passes.
double streamingReadGBs() {
    std::vector<double> a(std::size_t{32} << 20, 1.0);
    double best = 0.0, total = 0.0;
    for (int pass = 0; pass < 5; ++pass) {
        double sum[8] = {};
        const auto t0 = Clock::now();
        for (std::size_t i = 0; i < a.size(); i += 8)
            for (int k = 0; k < 8; ++k)
                sum[k] += a[i + static_cast<std::size_t>(k)];
        best = std::max(best, static_cast<double>(a.size() * sizeof(double)) / seconds(t0) / 1e9);
        for (double v : sum)
            total += v;
    }
    if (total == 42.0) std::puts(""); // never: the sums are used
    return best;
}

} // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::strcmp(argv[1], "--memory") == 0) {
        for (double mb : {0.5, 1.0, 2.0, 4.0, 8.0, 32.0, 256.0})
            std::printf("dependent_load_ns_%gMB %.1f\n", mb,
                        dependentLoadNs(static_cast<std::size_t>(mb * (1 << 20))));
        std::printf("streaming_read_GBs %.1f\n", streamingReadGBs());
        return 0;
    }
    if (argc > 1) {
        std::fprintf(stderr,
                     "dem-bench-machine: unknown option %s (usage: dem-bench-machine [--memory])\n",
                     argv[1]);
        return 2;
    }
    const double vector = speedUp(vectorWork, 16000000, 3); // ~0.1 s a run, as a benchmark run
    const double scalar = speedUp(scalarWork, 16000000, 3);
    const double trip = roundTripNs(3);
    std::printf("vector_speedup %.2f\nscalar_speedup %.2f\nline_round_trip_ns %.0f\n", vector,
                scalar, trip);
    return 0;
}
