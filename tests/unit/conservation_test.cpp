// Whole-system invariants of the integrator and pair loop on random dense packings: momentum,
// energy (with its dt^2 scaling), time reversibility, and bitwise independence of the thread count.
#include "dem_test_support.hpp"

#include "libdem/engine/sim/simulation.hpp"
#include "libdem/protocol/preparation.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

constexpr double kRatio = 1.4;

/// Random placement at packing fraction phi (strong initial overlaps) with random velocities and
/// spins; the velocities have zero total momentum up to round-off.
dem::Particles randomState(int n, double phi, std::uint64_t seed, double v_scale,
                           double& box_length) {
    box_length = dem::boxLengthFor(n, phi, kRatio);
    dem::Particles p = dem::placeRandomly(n, box_length, kRatio, seed);
    std::mt19937_64 rng(seed + 1000);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double px = 0.0, py = 0.0, m = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.vx[i] = v_scale * u(rng);
        p.vy[i] = v_scale * u(rng);
        p.omega[i] = v_scale * u(rng);
        px += p.mass[i] * p.vx[i];
        py += p.mass[i] * p.vy[i];
        m += p.mass[i];
    }
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.vx[i] -= px / m;
        p.vy[i] -= py / m;
    }
    return p;
}

struct Momentum {
    long double x, y;
};
Momentum momentum(const dem::Particles& p) {
    Momentum s{0.0L, 0.0L};
    for (std::size_t i = 0; i < p.size(); ++i) {
        s.x += static_cast<long double>(p.mass[i]) * p.vx[i];
        s.y += static_cast<long double>(p.mass[i]) * p.vy[i];
    }
    return s;
}

/// Kinetic (translational + rotational) plus elastic energy sum_{i<j} kn (d_ij - r)^2 / 2 by brute
/// force.
double totalEnergy(const dem::Simulation& sim, double kn) {
    const dem::Particles& p = sim.particles();
    long double e = 0.0L;
    for (std::size_t i = 0; i < p.size(); ++i) {
        e += 0.5L * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
        e += 0.5L * dem::diskInertia(p.mass[i], p.radius[i]) * p.omega[i] * p.omega[i];
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const dem::Separation s = sim.box().separation(p.x[i], p.y[i], p.x[j], p.y[j]);
            const double r = std::sqrt(s.dx * s.dx + s.dy * s.dy);
            const double d = p.radius[i] + p.radius[j];
            if (r < d) e += 0.5L * kn * (d - r) * (d - r);
        }
    }
    return static_cast<double>(e);
}

const dem::ContactParameters kFull = demtest::contactParameters(1.0, 2.0 / 7.0, 0.5, 0.5, 0.05);
const dem::ContactParameters kElastic = demtest::contactParameters(1.0, 1.0, 0.0, 0.0, 0.0);

// Guards Newton's third law in the full kernel: total momentum is conserved without shear.
TEST(UnitConservation, MomentumWithFrictionDampingAndAttraction) {
    double L = 0.0;
    const dem::Particles initial = randomState(200, 0.8, 21, 0.3, L);
    dem::Simulation sim(initial, dem::LeesEdwardsBox(L, L, 0.0, 2.5e-3), kFull,
                        demtest::settingsWithSkin(0.3));
    const Momentum p0 = momentum(sim.particles());
    ASSERT_LT(std::fabs(static_cast<double>(p0.x)), 1e-13);
    sim.setup(false);
    for (int k = 1; k <= 600; ++k) {
        sim.step(k % 100 == 0);
        const Momentum pk = momentum(sim.particles());
        ASSERT_NEAR(static_cast<double>(pk.x - p0.x), 0.0, 1e-13) << "step " << k;
        ASSERT_NEAR(static_cast<double>(pk.y - p0.y), 0.0, 1e-13) << "step " << k;
    }
    EXPECT_GT(sim.observables().coordination, 1.0) << "the packing must actually be in contact";
    EXPECT_GT(sim.neighborList().buildCount(), 1) << "the run should cross list rebuilds";
}

// Guards momentum along the gradient under shear: wrapping only shifts vx, so P_y is conserved.
TEST(UnitConservation, GradientMomentumUnderShear) {
    double L = 0.0;
    const dem::Particles initial = randomState(200, 0.8, 22, 0.3, L);
    dem::Simulation sim(initial, dem::LeesEdwardsBox(L, L, 0.05, 2.5e-3), kFull,
                        demtest::settingsWithSkin(0.3));
    const Momentum p0 = momentum(sim.particles());
    sim.setup(false);
    for (int k = 1; k <= 600; ++k) {
        sim.step(false);
        ASSERT_NEAR(static_cast<double>(momentum(sim.particles()).y - p0.y), 0.0, 1e-13)
            << "step " << k;
    }
}

// Guards energy conservation of the undamped, frictionless, repulsive system and its dt^2 scaling.
TEST(UnitConservation, EnergyDriftScalesWithTimeStepSquared) {
    double L = 0.0;
    const dem::Particles initial = randomState(200, 0.7, 23, 0.3, L);
    const double t_end = 2.5;
    std::vector<double> max_error;
    for (const double dt : {4e-3, 2e-3}) {
        dem::Simulation sim(initial, dem::LeesEdwardsBox(L, L, 0.0, dt), kElastic,
                            demtest::settingsWithSkin(0.3));
        sim.setup(false);
        const double e0 = totalEnergy(sim, 1.0);
        const int steps = static_cast<int>(std::lround(t_end / dt));
        const int every = steps / 50;
        double worst = 0.0;
        for (int k = 1; k <= steps; ++k) {
            sim.step(false);
            if (k % every == 0) worst = std::max(worst, std::fabs(totalEnergy(sim, 1.0) - e0) / e0);
        }
        max_error.push_back(worst);
    }
    EXPECT_LT(max_error[0], 2e-5) << "relative energy error at dt = 4e-3";
    EXPECT_GT(max_error[1], 0.0);
    const double ratio = max_error[0] / max_error[1];
    EXPECT_GT(ratio, 3.0) << "errors " << max_error[0] << ", " << max_error[1];
    EXPECT_LT(ratio, 5.5) << "errors " << max_error[0] << ", " << max_error[1];
}

/// Largest Lees-Edwards distance between matching particles of two states.
double maxDisplacement(const dem::LeesEdwardsBox& box, const dem::Particles& a,
                       const dem::Particles& b) {
    double worst = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        const dem::Separation s = box.separation(a.x[i], a.y[i], b.x[i], b.y[i]);
        worst = std::max(worst, std::hypot(s.dx, s.dy));
    }
    return worst;
}

/// Runs K steps, reverses velocities, spins (and the shear), runs K steps; returns the largest
/// distance to the initial positions.
double reversalError(const dem::ContactParameters& c, double rate, int steps, double& travelled) {
    double L = 0.0;
    const dem::Particles initial = randomState(200, 0.75, 24, 0.3, L);
    dem::Simulation sim(initial, dem::LeesEdwardsBox(L, L, rate, 2.5e-3), c,
                        demtest::settingsWithSkin(0.3));
    const dem::Particles start = sim.particles();
    sim.setup(false);
    for (int k = 0; k < steps; ++k)
        sim.step(false);
    travelled = maxDisplacement(sim.box(), start, sim.particles());
    dem::Particles& p = sim.particles();
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.vx[i] = -p.vx[i];
        p.vy[i] = -p.vy[i];
        p.omega[i] = -p.omega[i];
    }
    sim.box().changeShearRate(-rate);
    for (int k = 0; k < steps; ++k)
        sim.step(false);
    return maxDisplacement(sim.box(), start, sim.particles());
}

// Guards time reversibility of velocity Verlet with the conservative (repulsive) contact law.
TEST(UnitConservation, TimeReversibleWithoutDissipation) {
    double travelled = 0.0;
    EXPECT_LT(reversalError(kElastic, 0.0, 400, travelled), 1e-10);
    EXPECT_GT(travelled, 0.1) << "particles must have moved";
}

// Guards reversibility of the attractive law and of Lees-Edwards images (rate reversed with v).
TEST(UnitConservation, TimeReversibleWithAttractionUnderShear) {
    double travelled = 0.0;
    const dem::ContactParameters attractive = demtest::contactParameters(1.0, 1.0, 0.0, 0.0, 0.05);
    EXPECT_LT(reversalError(attractive, 0.05, 400, travelled), 1e-10);
    EXPECT_GT(travelled, 0.1);
}

/// A sheared run with every effect on; the final state and observables.
struct RunResult {
    dem::Particles p;
    dem::Observables o;
};
RunResult shearedRun(int threads, double perturb_x0 = 0.0) {
    const int saved = omp_get_max_threads();
    omp_set_num_threads(threads);
    double L = 0.0;
    dem::Particles initial = randomState(400, 0.8, 25, 0.2, L);
    initial.x[0] += perturb_x0;
    dem::Simulation sim(initial, dem::LeesEdwardsBox(L, L, 0.02, 2.5e-3), kFull,
                        demtest::settingsWithSkin(0.3));
    sim.setup(true);
    for (int k = 1; k <= 300; ++k)
        sim.step(k % 50 == 0);
    omp_set_num_threads(saved);
    return {sim.particles(), sim.observables()};
}

// Guards bitwise independence of the result from the number of OpenMP threads.
TEST(UnitConservation, BitwiseIdenticalForOneAndTwoThreads) {
    const RunResult one = shearedRun(1);
    const RunResult two = shearedRun(2);
    const dem::Particles& a = one.p;
    const dem::Particles& b = two.p;
    ASSERT_EQ(a.size(), b.size());
    int differing = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        differing += a.x[i] != b.x[i] || a.y[i] != b.y[i] || a.vx[i] != b.vx[i] ||
                     a.vy[i] != b.vy[i] || a.omega[i] != b.omega[i] || a.fx[i] != b.fx[i] ||
                     a.fy[i] != b.fy[i] || a.torque[i] != b.torque[i];
    }
    EXPECT_EQ(differing, 0) << "particles whose state differs between 1 and 2 threads";
    EXPECT_EQ(one.o.total.xy, two.o.total.xy);
    EXPECT_EQ(one.o.total.pressure(), two.o.total.pressure());
    EXPECT_EQ(one.o.coordination, two.o.coordination);
    EXPECT_EQ(one.o.torque_sign_correlation, two.o.torque_sign_correlation);
    EXPECT_EQ(one.o.max_overlap, two.o.max_overlap);
    EXPECT_EQ(one.o.max_overlap_fraction, two.o.max_overlap_fraction);
    EXPECT_EQ(one.o.max_overlap_id_i, two.o.max_overlap_id_i);
    EXPECT_EQ(one.o.max_overlap_id_j, two.o.max_overlap_id_j);
    EXPECT_LT(one.o.max_overlap_id_i, one.o.max_overlap_id_j) << "the pair by its smaller id first";
    EXPECT_GT(one.o.coordination, 1.0);
}

// Guards the contact pass of a sample (C_tau, the largest overlap and its fraction, the pair's
// ids) against every pair of particles, brute force: the pass skips the square root for contacts
// that cannot reach the largest so far, which must change no bit.
// A random sheared state, and a square lattice whose contacts all overlap by exactly the same
// amount, so that the pair named is the tie-break's (the lowest ids), whatever the visiting order.
void expectContactObservablesMatchBruteForce(const dem::Simulation& sim) {
    const dem::Particles& p = sim.particles(); // id order
    const dem::Observables& o = sim.observables();
    long long sign_sum = 0, entries = 0;
    double max_overlap = 0.0, max_fraction = 0.0;
    std::int64_t id_i = -1, id_j = -1;
    const auto sign = [](double v) { return (v > 0.0) - (v < 0.0); };
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const dem::Separation s = sim.box().separation(p.x[i], p.y[i], p.x[j], p.y[j]);
            const double rsq = s.dx * s.dx + s.dy * s.dy;
            const double radsum = p.radius[i] + p.radius[j];
            if (!(rsq < radsum * radsum)) continue;
            entries += 2; // both rows hold the pair
            sign_sum += 2 * sign(p.torque[i]) * sign(p.torque[j]);
            const double overlap = radsum - std::sqrt(rsq);
            max_overlap = std::max(max_overlap, overlap);
            const double fraction = overlap / radsum;
            const std::int64_t a = std::min(p.id[i], p.id[j]), b = std::max(p.id[i], p.id[j]);
            if (fraction > max_fraction ||
                (fraction == max_fraction && std::pair(a, b) < std::pair(id_i, id_j))) {
                max_fraction = fraction;
                id_i = a;
                id_j = b;
            }
        }
    ASSERT_GT(entries, 400) << "the state should be dense";
    EXPECT_EQ(o.coordination, static_cast<double>(entries) / static_cast<double>(p.size()));
    EXPECT_EQ(o.torque_sign_correlation,
              static_cast<double>(sign_sum) / static_cast<double>(entries));
    EXPECT_EQ(o.max_overlap, max_overlap);
    EXPECT_EQ(o.max_overlap_fraction, max_fraction);
    EXPECT_EQ(o.max_overlap_id_i, id_i);
    EXPECT_EQ(o.max_overlap_id_j, id_j);
}

TEST(UnitConservation, ContactObservablesMatchAllPairsByBruteForce) {
    double L = 0.0;
    const dem::Particles initial = randomState(400, 0.84, 31, 0.2, L);
    dem::Simulation sim(initial, dem::LeesEdwardsBox(L, L, 0.02, 2.5e-3), kFull,
                        demtest::settingsWithSkin(0.3));
    sim.setup(true);
    for (int k = 1; k <= 200; ++k)
        sim.step(k == 200);
    expectContactObservablesMatchBruteForce(sim);
}

TEST(UnitConservation, TiedOverlapsNameThePairOfLowestIds) {
    constexpr int kSide = 16;
    double unused = 0.0;
    dem::Particles lattice = randomState(kSide * kSide, 0.5, 3, 0.0, unused);
    // Ids in ascending order, sites shuffled: ids are not in the order of space.
    std::vector<int> site(lattice.size());
    for (std::size_t k = 0; k < site.size(); ++k)
        site[k] = static_cast<int>(k);
    std::shuffle(site.begin(), site.end(), std::mt19937_64(5));
    for (std::size_t k = 0; k < lattice.size(); ++k) {
        lattice.x[k] = 0.5 + static_cast<double>(site[k] % kSide); // spacing 1, exactly
        lattice.y[k] = 0.5 + static_cast<double>(site[k] / kSide);
        lattice.radius[k] = 0.5078125; // overlap 1/64 with each of four neighbours, exactly
        lattice.mass[k] = 1.0;
        lattice.vx[k] = lattice.vy[k] = lattice.omega[k] = 0.0;
    }
    dem::Simulation sim(lattice, dem::LeesEdwardsBox(kSide, kSide, 0.0, 2.5e-3), kFull,
                        demtest::settingsWithSkin(0.3));
    sim.setup(true);
    ASSERT_EQ(sim.observables().coordination, 4.0);
    expectContactObservablesMatchBruteForce(sim);
}

} // namespace
