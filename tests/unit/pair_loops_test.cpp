// The once-per-pair loop (used on steps without a sample) against the two-sided loop (sample
// steps, the reference): forces, torques and both copies of every spring must agree bit for
// bit, for every combination of effects and history mode, under shear, over several rounds.
#include "libdem/contact/pair_kernel.hpp"
#include "libdem/prepare/preparation.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <random>

namespace {

using namespace dem::contact;

bool sameBits(double a, double b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

template <class Cohesion, class Damping, class Friction, bool Update>
void compareLoops(const ContactLaw<Cohesion, Damping, Friction>& law, const char* name) {
    const int n = 203;
    const double l = dem::boxLengthFor(n, 0.82, 1.4);
    dem::Particles p = dem::placeRandomly(n, l, 1.4, 17);
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (int i = 0; i < n; ++i) {
        p.vx[i] = u(rng);
        p.vy[i] = u(rng);
        p.omega[i] = u(rng);
    }
    dem::LeesEdwardsBox box(l, l, 0.05, 2.5e-3);
    box.setStep(777);
    const double range = (1.0 + 2.0 * 0.05) * 1.4;
    dem::NeighborList a(range, 0.3, Friction::hasHistory), b(range, 0.3, Friction::hasHistory);
    a.build(p, box);
    b.build(p, box);
    if constexpr (Friction::hasHistory) {
        // Antisymmetric springs, as a running simulation holds them.
        for (std::size_t i = 0; i < p.size(); ++i)
            for (std::uint32_t s = a.rowBegin(i); s < a.rowEnd(i); ++s)
                if (a.neighbor(s) > i) {
                    const double sx = 0.01 * u(rng), sy = 0.01 * u(rng);
                    const std::uint32_t back = a.partners()[s];
                    a.history().sx[s] = b.history().sx[s] = sx;
                    a.history().sy[s] = b.history().sy[s] = sy;
                    a.history().sx[back] = b.history().sx[back] = -sx;
                    a.history().sy[back] = b.history().sy[back] = -sy;
                }
    }
    dem::Particles pa = p, pb = p;
    dem::ParticleVirials virials;
    virials.resize(n);
    for (int round = 0; round < 4; ++round) {
        computePairForces<Cohesion, Damping, Friction, true, Update>(law, pa, box, a, &virials);
        computePairForcesOnce<Cohesion, Damping, Friction, Update>(law, pb, box, b);
        for (int i = 0; i < n; ++i)
            ASSERT_TRUE(sameBits(pa.fx[i], pb.fx[i]) && sameBits(pa.fy[i], pb.fy[i]) &&
                        sameBits(pa.torque[i], pb.torque[i]))
                << name << " round " << round << " particle " << i << ": " << pa.fx[i] << " vs "
                << pb.fx[i];
        if constexpr (Friction::hasHistory) {
            for (std::size_t k = 0; k < a.history().sx.size(); ++k)
                ASSERT_TRUE(sameBits(a.history().sx[k], b.history().sx[k]) &&
                            sameBits(a.history().sy[k], b.history().sy[k]))
                    << name << " round " << round << " spring slot " << k;
        }
    }
}

template <class Cohesion, class Damping, class Friction>
void bothModes(const ContactLaw<Cohesion, Damping, Friction>& law, const char* name) {
    compareLoops<Cohesion, Damping, Friction, false>(law, name);
    compareLoops<Cohesion, Damping, Friction, true>(law, name);
}

// Guards: evaluating each pair once and writing its exact negation to the partner slot is the
// two-sided arithmetic, bit for bit, for all 8 effect sets.
TEST(UnitPairLoops, OncePerPairLoopIsBitIdenticalToTwoSidedLoop) {
    const LinearRepulsion normal{1.0};
    const PiecewiseLinearCohesion cohesion{1.0, 1.05, 1.1};
    const ViscousNormalDamping damping{1.0};
    const CoulombFriction friction{1.0, 1.0, 2.5e-3};
    bothModes(ContactLaw<NoCohesion, NoDamping, NoFriction>{normal, {}, {}, {}}, "repulsion");
    bothModes(ContactLaw<NoCohesion, ViscousNormalDamping, NoFriction>{normal, {}, damping, {}},
              "damping");
    bothModes(ContactLaw<NoCohesion, NoDamping, CoulombFriction>{normal, {}, {}, friction},
              "friction");
    bothModes(
        ContactLaw<NoCohesion, ViscousNormalDamping, CoulombFriction>{
            normal, {}, damping, friction},
        "dry");
    bothModes(ContactLaw<PiecewiseLinearCohesion, NoDamping, NoFriction>{normal, cohesion, {}, {}},
              "attraction");
    bothModes(
        ContactLaw<PiecewiseLinearCohesion, ViscousNormalDamping, NoFriction>{
            normal, cohesion, damping, {}},
        "attraction+damping");
    bothModes(
        ContactLaw<PiecewiseLinearCohesion, NoDamping, CoulombFriction>{
            normal, cohesion, {}, friction},
        "attraction+friction");
    bothModes(
        ContactLaw<PiecewiseLinearCohesion, ViscousNormalDamping, CoulombFriction>{
            normal, cohesion, damping, friction},
        "full");
}

} // namespace
