// dem-bench-kernel: time the pair kernel alone on a fixed state, so that a change to the kernel is
// measured without the trajectory changing under it, and the whole time step beside it.
//
// Usage: dem-bench-kernel DATA_FILE [warm-up steps] [repetitions] [attraction a]
// (the paper's model, dry unless a is given, rate 1e-4, dt 2.5e-3; threads from OMP_NUM_THREADS).
// The state after the warm-up steps is frozen; each repetition evaluates the forces and advances
// the springs as a time step does, then puts the springs back. The time step is timed as
// Simulation::step() and as Simulation::advance(). The machine is noisy: compare builds
// interleaved, min of runs. The force evaluation runs on a list built afresh from the warmed-up
// state, whose kernel order is not the storage order the simulation renumbered to at its last
// build, so its force writes scatter a little, and it also copies the springs back between
// repetitions: beyond the caches the line can exceed a whole step (N = 65536: 16 to 18 ns against
// 15 to 17), so judge large systems by the time-step lines. A third line times the kernel's loads
// and stores alone, without its arithmetic (loadsAlone): how much of the cost of a large system is
// moving its data. A fourth line times the force evaluation tile by tile, each tile evaluated 4
// times in a row (the best case of temporal blocking: the data of a tile in cache).
#include "libdem/engine/contact/pair_kernel.hpp"
#include "libdem/engine/sim/simulation.hpp"
#include "libdem/format/lammps_data.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

/// The pair kernel's memory traffic without its arithmetic: the same traversal of the blocks and
/// their reachable slots, the same prefetches, loads (own and neighbour records, transposed; row
/// lengths; entries; springs; damping coefficients where the kernel reads them) and stores (springs
/// of the slots it reads, forces). Returns seconds per evaluation, best of 5 rounds. What a system
/// beyond the caches pays for this alone bounds what any arithmetic could win back.
double loadsAlone(const dem::NeighborList& list, const std::vector<dem::simd::ParticleRecord>& recs,
                  dem::TangentialHistory& springs, const std::vector<double>& eta_n,
                  dem::Particles& p, double approach, bool large, int reps) {
    using namespace dem;
    constexpr int W = simd::kLanes;
    const std::uint32_t* nbr = list.slotNeighbors();
    const double* lengths = list.rowLengths();
    const std::uint32_t* order = list.kernelOrder().data();
    const simd::ParticleRecord* rec = recs.data();
    double* hx = springs.sx.empty() ? nullptr : springs.sx.data();
    double* hy = springs.sy.empty() ? nullptr : springs.sy.data();
    const double* eta = eta_n.empty() ? nullptr : eta_n.data();
    const std::size_t blocks = list.blockCount(), n = p.size();
    double best = 1e30;
    for (int round = 0; round < 5; ++round) {
        const auto t0 = std::chrono::steady_clock::now();
        for (int r = 0; r < reps / 5; ++r)
            for (std::size_t b = 0; b < blocks; ++b) {
                if (large) { // the kernel's own prefetches (a large system has no eta table)
                    if (hx)
                        contact::prefetchBlocksAhead<false, true>(list, rec, nullptr, hx, hy, b,
                                                                  blocks, approach);
                    else
                        contact::prefetchBlocksAhead<false, false>(list, rec, nullptr, nullptr,
                                                                   nullptr, b, blocks, approach);
                }
                std::uint32_t own[W];
                for (int l = 0; l < W; ++l)
                    own[l] = static_cast<std::uint32_t>(b * W + l);
                const simd::RecordLanes I = simd::loadTransposed(rec, own);
                simd::VecD sum = I.x + I.y + I.vx + simd::load(lengths + b * W);
                const std::uint32_t slots = list.reachableSlots(b, approach);
                const std::size_t first = list.blockStart(b);
                for (std::uint32_t s = 0; s < slots; ++s) {
                    const std::size_t e = first + std::size_t{s} * W;
                    const simd::RecordLanes J = simd::loadTransposed(rec, nbr + e);
                    sum = sum + J.x + J.y + J.vx + J.vy + J.radius + J.radius_omega;
                    if (eta) sum = sum + simd::load(eta + e);
                    if (hx) { // stored back as the kernel stores the springs it advances
                        const simd::VecD sx = simd::load(hx + e), sy = simd::load(hy + e);
                        sum = sum + sx + sy;
                        simd::store(hx + e, sx);
                        simd::store(hy + e, sy);
                    }
                }
                for (int l = 0; l < W && b * W + l < n; ++l) {
                    const std::uint32_t i = order[b * W + l];
                    p.fx[i] = sum.lo[l % 8];
                    p.fy[i] = sum.hi[l % 8];
                    p.torque[i] = sum.lo[(l + 1) % 8];
                }
            }
        best = std::min(best, seconds(t0) / (reps / 5));
    }
    return best;
}

} // namespace

int main(int argc, char** argv) try {
    if (argc < 2 || argc > 5) {
        std::fprintf(stderr, "usage: dem-bench-kernel DATA_FILE [warm-up steps] [repetitions] "
                             "[attraction]\n");
        return 2;
    }
    const int warm = argc > 2 ? std::atoi(argv[2]) : 500;
    const int reps = std::max(5, argc > 3 ? std::atoi(argv[3]) : 1000);
    dem::LammpsData d = dem::readLammpsData(argv[1]);
    dem::LeesEdwardsBox box(d.xhi - d.xlo, d.yhi - d.ylo, 1e-4, 2.5e-3);
    box.setOrigin(d.xlo, d.ylo);
    box.setReference(0, d.xy, 0.0);
    dem::ContactParameters c;
    if (argc > 4) c.attraction = std::atof(argv[4]);
    const dem::SimulationSettings settings;
    dem::Simulation sim(d.particles, box, c, settings);
    for (int s = 0; s < warm; ++s)
        sim.step(false);

    dem::Particles p = sim.particles();
    dem::ForceField ff(c, box.dt());
    dem::NeighborList list(ff.interactionRange(dem::maxRadius(p)), settings.skin, ff.needsHistory(),
                           c.rangeFactor());
    list.build(p, sim.box());
    dem::importHistory(list, p, sim.exportHistory());
    const dem::TangentialHistory springs = list.history();
    std::vector<dem::simd::ParticleRecord> records;
    dem::gatherRecords(p, list, records);
    double best = 1e30;
    for (int round = 0; round < 5; ++round) {
        double t = 0.0;
        for (int r = 0; r < reps / 5; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            ff.compute(records, p, sim.box(), list, nullptr, true);
            t += seconds(t0);
            list.history() = springs;
        }
        best = std::min(best, t / (reps / 5));
    }
    const double n = static_cast<double>(p.size());
    std::printf("force evaluation: %.2f ns per particle (N = %zu, best of 5 rounds)\n",
                best * 1e9 / n, p.size());
    {
        dem::TangentialHistory scratch = springs;
        const bool large = ff.largeSystem(list);
        // Where the kernel reads a damping table, one of its size (the values do not matter to
        // the traffic; ForceField keeps its own table private).
        std::vector<double> eta_n;
        if (!large && c.hasDamping()) eta_n.assign(list.tableSize(), 1.0);
        const double loads =
            loadsAlone(list, records, scratch, eta_n, p, list.approach(), large, reps);
        std::printf(
            "the kernel's loads and stores alone: %.2f ns per particle (best of 5 rounds)\n",
            loads * 1e9 / n);
    }

    {
        // The best case of temporal blocking (several steps over one part of the box while its
        // data are in cache): the force evaluation over tiles of kReuseTileBlocks blocks, each
        // tile evaluated kReuseEvaluations times in a row before the next, per evaluation. Only
        // the springs change between the evaluations of a tile (the positions are frozen), so
        // each does the same work; the first pays for bringing the tile's data in, the others
        // find them in cache. What it saves against the force evaluation above bounds what any
        // such scheme could win, before paying for its own bookkeeping.
        constexpr std::size_t kReuseTileBlocks = 32;
        constexpr int kReuseEvaluations = 4;
        dem::TangentialHistory kept = list.history();
        ff.prepare(records, list);
        const std::size_t blocks = list.blockCount();
        double best_reuse = 1e30;
        for (int round = 0; round < 5; ++round) {
            const auto t0 = std::chrono::steady_clock::now();
            for (std::size_t b0 = 0; b0 < blocks; b0 += kReuseTileBlocks)
                for (int r = 0; r < kReuseEvaluations; ++r)
                    ff.computeBlocks(records, p, sim.box(), list, nullptr, true, b0,
                                     std::min(blocks, b0 + kReuseTileBlocks), list.approach());
            best_reuse = std::min(best_reuse, seconds(t0) / kReuseEvaluations);
            list.history() = kept;
        }
        std::printf("tiles of %zu particles evaluated %d times in a row: %.2f ns per particle "
                    "per evaluation (best of 5 rounds)\n",
                    kReuseTileBlocks * dem::simd::kLanes, kReuseEvaluations,
                    best_reuse * 1e9 / static_cast<double>(p.size()));
    }

    // Steps one call at a time (as a caller that looks at every step) and in runs (as dem-sim
    // runs the steps between two samples), alternately, best of 5 rounds each.
    double one_by_one = 1e30, in_runs = 1e30;
    for (int round = 0; round < 5; ++round) {
        auto t0 = std::chrono::steady_clock::now();
        for (int s = 0; s < reps / 5; ++s)
            sim.step(false);
        one_by_one = std::min(one_by_one, seconds(t0) / (reps / 5));
        t0 = std::chrono::steady_clock::now();
        sim.advance(reps / 5);
        in_runs = std::min(in_runs, seconds(t0) / (reps / 5));
    }
    std::printf("time step, one call each: %.2f ns per particle-step (best of 5 rounds)\n",
                one_by_one * 1e9 / n);
    std::printf("time step, runs of %d steps: %.2f ns per particle-step\n", reps / 5,
                in_runs * 1e9 / n);
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "dem-bench-kernel: %s\n", e.what());
    return 1;
}
