// dem-bench-machine: what the machine gives two threads at this moment, as context for the
// thread scaling in docs/performance.md. A shared VM may place its two vCPUs on one physical core,
// on two cores of one CCD or on two CCDs, and move them; the same code then scales differently.
//
// Prints: the speed-up of a compute-bound AVX-512 loop (independent multiply-add chains with a
// square root and a division, the pair kernel's kind of work) on two threads over one, the same
// for a scalar latency-bound loop (LAMMPS's kind), and the time for a cache line to go from one
// thread to the other and back. Usage: dem-bench-machine
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since) {
    return std::chrono::duration<double>(Clock::now() - since).count();
}

/// Eight independent chains of 8-wide multiply-add, two of them through a square root and a
/// division: throughput-bound on the vector units. The result keeps the compiler honest.
double vectorWork(long iterations) {
    typedef double Reg __attribute__((vector_size(64)));
    Reg chain[8];
    for (int c = 0; c < 8; ++c)
        chain[c] = Reg{} + (1.0 + 1e-3 * c);
    const Reg factor = Reg{} + 0.9999, offset = Reg{} + 1e-4;
    for (long k = 0; k < iterations; ++k) {
        for (Reg& c : chain)
            c = c * factor + offset;
        for (int c = 0; c < 2; ++c) {
            Reg root;
            for (int l = 0; l < 8; ++l)
                root[l] = __builtin_sqrt(chain[c][l] + offset[l]);
            chain[c] = chain[c] / root;
            chain[c] = chain[c] * chain[c];
        }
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

/// Best of `rounds`: two threads' rate over one thread's.
template <class Work> double speedUp(Work work, long iterations, int rounds) {
    double one = 1e30, two = 1e30;
    for (int r = 0; r < rounds; ++r) {
        one = std::min(one, sideBySide(1, work, iterations));
        two = std::min(two, sideBySide(2, work, iterations));
    }
    return 2.0 * one / two;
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

} // namespace

int main() {
    const double vector = speedUp(vectorWork, 2000000, 3);
    const double scalar = speedUp(scalarWork, 2000000, 3);
    const double trip = roundTripNs(3);
    std::printf("vector_speedup %.2f\nscalar_speedup %.2f\nline_round_trip_ns %.0f\n", vector,
                scalar, trip);
    return 0;
}
