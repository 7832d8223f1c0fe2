#pragma once
// Small builders shared by the unit tests: explicit disk sets and simulations around them.
// Units d0 = m0 = kn = 1; a disk of diameter d has mass d^2 unless a mass is given.
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/model_parameters.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/sim/simulation.hpp"

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

namespace demtest {

struct Disk {
    double d;
    double x, y;
    double vx = 0.0, vy = 0.0, omega = 0.0;
    double mass = -1.0; ///< negative: d^2
};

/// Particles with ids 1..N in the given order.
inline dem::Particles makeParticles(const std::vector<Disk>& disks) {
    dem::Particles p;
    p.resize(disks.size());
    for (std::size_t i = 0; i < disks.size(); ++i) {
        const Disk& k = disks[i];
        p.id[i] = static_cast<std::int64_t>(i) + 1;
        p.type[i] = k.d > 1.0 ? 2 : 1;
        p.radius[i] = 0.5 * k.d;
        p.mass[i] = k.mass > 0.0 ? k.mass : k.d * k.d;
        p.x[i] = k.x;
        p.y[i] = k.y;
        p.vx[i] = k.vx;
        p.vy[i] = k.vy;
        p.omega[i] = k.omega;
    }
    return p;
}

/// Disks in a square box of side `box` sheared at `rate` (dt 2.5e-3), default engine settings.
inline dem::Simulation makeSimulation(const std::vector<Disk>& disks, double box, double rate,
                                      const dem::ContactParameters& c) {
    return dem::Simulation(makeParticles(disks), dem::LeesEdwardsBox(box, box, rate, 2.5e-3), c,
                           {});
}

inline dem::ContactParameters contactParameters(double kn, double kt, double mu, double gamma_n,
                                                double attraction) {
    dem::ContactParameters c;
    c.kn = kn;
    c.kt = kt;
    c.mu = mu;
    c.gamma_n = gamma_n;
    c.attraction = attraction;
    return c;
}

inline dem::SimulationSettings settingsWithSkin(double skin, int profile_bins = 0) {
    dem::SimulationSettings s;
    s.skin = skin;
    s.profile_bins = profile_bins;
    // The tests probe arbitrary, unrelaxed states with deep overlaps; the run guard has its own
    // test.
    s.max_overlap_fraction = 0.0;
    return s;
}

/// A dense, jittered bidisperse lattice of side x side disks (phi about 0.8) with random velocities
/// and spins, in a square box of side `box_length`.
inline dem::Particles denseLattice(int side, double& box_length) {
    const double spacing = 1.08;
    box_length = side * spacing;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> jitter(-0.04, 0.04), speed(-0.05, 0.05);
    std::vector<Disk> disks;
    for (int iy = 0; iy < side; ++iy)
        for (int ix = 0; ix < side; ++ix) {
            const double d = (ix + iy) % 2 == 0 ? 1.0 : 1.25;
            disks.push_back({d, (ix + 0.5) * spacing + jitter(rng),
                             (iy + 0.5) * spacing + jitter(rng), speed(rng), speed(rng),
                             4.0 * speed(rng)});
        }
    return makeParticles(disks);
}

/// |a - b| <= rel * max(|a|, |b|), with an absolute floor for values that should be zero.
inline bool closeRel(double a, double b, double rel, double abs_floor = 0.0) {
    return std::fabs(a - b) <= rel * std::fmax(std::fabs(a), std::fabs(b)) + abs_floor;
}

inline bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

/// The first field in which two states differ, or "" when every bit agrees.
inline std::string firstDifference(const dem::Particles& a, const dem::Particles& b) {
    if (a.size() != b.size()) return "sizes";
    for (std::size_t i = 0; i < a.size(); ++i) {
        const std::string who = " of particle " + std::to_string(i);
        if (!sameBits(a.x[i], b.x[i])) return "x" + who;
        if (!sameBits(a.y[i], b.y[i])) return "y" + who;
        if (!sameBits(a.vx[i], b.vx[i])) return "vx" + who;
        if (!sameBits(a.vy[i], b.vy[i])) return "vy" + who;
        if (!sameBits(a.omega[i], b.omega[i])) return "omega" + who;
        if (!sameBits(a.fx[i], b.fx[i])) return "fx" + who;
        if (!sameBits(a.fy[i], b.fy[i])) return "fy" + who;
        if (!sameBits(a.torque[i], b.torque[i])) return "torque" + who;
    }
    return "";
}

inline std::string firstSpringDifference(const std::vector<dem::ContactRecord>& a,
                                         const std::vector<dem::ContactRecord>& b) {
    if (a.size() != b.size())
        return "spring counts " + std::to_string(a.size()) + " and " + std::to_string(b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        if (a[k].id_i != b[k].id_i || a[k].id_j != b[k].id_j || !sameBits(a[k].sx, b[k].sx) ||
            !sameBits(a[k].sy, b[k].sy))
            return "spring " + std::to_string(k);
    return "";
}

/// OpenMP's thread count for a scope (restored at its end).
class ThreadCount {
public:
    explicit ThreadCount(int threads) : saved_(omp_get_max_threads()) {
        omp_set_num_threads(threads);
    }
    ~ThreadCount() { omp_set_num_threads(saved_); }
    ThreadCount(const ThreadCount&) = delete;
    ThreadCount& operator=(const ThreadCount&) = delete;

private:
    int saved_;
};

} // namespace demtest
