// The statistics recomputed from a frame's pairs (libanalysis/stats/frame_observables,
// libanalysis/dist/contact_distributions), on frames of two to four disks worked out by hand: the
// stress parts by the force that carries them, a shell pair kept out of the contacts, a contact
// across the Lees-Edwards boundary, sgn(0) = 0 in C_tau, the contact-force PDFs and the Coulomb
// fraction.
#include "libanalysis/dist/contact_distributions.hpp"
#include "libanalysis/frame_pass.hpp"
#include "libanalysis/stats/frame_observables.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace {

struct Disk {
    double x, y, torque = 0.0;
};

/// Disks of d = 1, mass 1 and species 1 in a 4 x 4 box at rest, ids 1.., with `pairs`.
dem::Frame frameOf(const std::vector<Disk>& disks, std::vector<dem::FramePair> pairs,
                   double offset = 0.0) {
    dem::Frame f;
    f.lx = f.ly = 4.0;
    f.offset = offset;
    f.shear_velocity = 0.4; // rate 0.1
    f.particles.resize(disks.size());
    for (std::size_t i = 0; i < disks.size(); ++i) {
        dem::Particles& p = f.particles;
        p.id[i] = static_cast<std::int64_t>(i) + 1;
        p.type[i] = 1;
        p.radius[i] = 0.5;
        p.mass[i] = 1.0;
        p.x[i] = disks[i].x;
        p.y[i] = disks[i].y;
        p.torque[i] = disks[i].torque;
    }
    f.pressure.assign(disks.size(), 0.0);
    f.pairs = std::move(pairs);
    return f;
}

// Disks 1 (1, 1) and 2 (1.9, 1) overlap by 0.1: F_c = 0.1, F_d = 0.02 along n_12 = (-1, 0), and
// F_t = (0, 0.03) on 1; disk 3 at (1, 2.05) is in 1's shell, F_c = -0.05 along n_13 = (0, -1).
// With A = 16 and r_12 = (-0.9, 0), r_13 = (0, -1.05):
//   repulsive  sigma_xx = -(1/A)(-0.9)(-0.1) = -0.005625, pressure 0.0028125;
//   dissipative sigma_xx = -(1/A)(-0.9)(-0.02) = -0.001125;
//   tangential sigma_xy = -(1/A)(-0.9)(0.03) = 0.0016875, sigma_yx = 0;
//   attractive sigma_yy = -(1/A)(-1.05)(0.05) = 0.00328125, pressure -0.001640625;
// z = 2 * 1 contact / 3 disks; C_tau = sgn(tau_1) sgn(tau_2); the largest overlap 0.1.
TEST(UnitFrameStatistics, StressPartsCountsAndTorqueSignsByHand) {
    const std::vector<dem::FramePair> pairs = {{1, 2, 0.1, 0.02, 0.0, 0.03},
                                               {1, 3, -0.05, 0.0, 0.0, 0.0}};
    const dem::Frame f = frameOf({{1.0, 1.0, 0.015}, {1.9, 1.0, 0.015}, {1.0, 2.05, -0.2}}, pairs);
    const dem::Observables o = dem::analysis::frameObservables(f, 0.25, 1);
    using P = dem::VirialPart;
    const auto& part = o.part;
    EXPECT_NEAR(part[static_cast<int>(P::Repulsive)].xx, -0.005625, 1e-15);
    EXPECT_NEAR(part[static_cast<int>(P::Repulsive)].pressure(), 0.0028125, 1e-15);
    EXPECT_NEAR(part[static_cast<int>(P::Dissipative)].xx, -0.001125, 1e-15);
    EXPECT_NEAR(part[static_cast<int>(P::Tangential)].xy, 0.0016875, 1e-15);
    EXPECT_EQ(part[static_cast<int>(P::Tangential)].yx, 0.0);
    EXPECT_NEAR(part[static_cast<int>(P::Attractive)].yy, 0.00328125, 1e-15);
    EXPECT_NEAR(part[static_cast<int>(P::Attractive)].pressure(), -0.001640625, 1e-15);
    EXPECT_NEAR(o.total.xy, 0.0016875, 1e-15) << "at rest: no kinetic part";
    EXPECT_NEAR(o.total.pressure(), 0.0028125 + 0.0005625 - 0.001640625, 1e-15)
        << "the parts sum to the total";
    EXPECT_DOUBLE_EQ(o.coordination, 2.0 / 3.0);
    EXPECT_EQ(o.torque_sign_correlation, 1.0) << "the shell pair (opposite torques) is no contact";
    EXPECT_NEAR(o.max_overlap, 0.1, 1e-15);
    EXPECT_EQ(o.strain, 0.25);

    const dem::Frame still = frameOf({{1.0, 1.0, 0.015}, {1.9, 1.0, 0.0}, {1.0, 2.05}}, pairs);
    EXPECT_EQ(dem::analysis::frameObservables(still, 0.0, 1).torque_sign_correlation, 0.0)
        << "sgn(0) = 0";
}

// Offset 0.5: disk 2 at (1.5, 3.35) has its image below at (1.0, -0.65), 0.95 under disk 1 at
// (1.0, 0.3): r_12 = (0, 0.95), F_c = 0.05 along (0, 1), sigma_yy = -(1/16)(0.95)(0.05).
TEST(UnitFrameStatistics, ContactAcrossTheLeesEdwardsBoundary) {
    const dem::Frame f = frameOf({{1.0, 0.3}, {1.5, 3.35}}, {{1, 2, 0.05, 0.0, 0.0, 0.0}}, 0.5);
    const dem::Observables o = dem::analysis::frameObservables(f, 0.0, 1);
    const auto& rep = o.part[static_cast<int>(dem::VirialPart::Repulsive)];
    EXPECT_NEAR(rep.yy, -0.95 * 0.05 / 16.0, 1e-15);
    EXPECT_NEAR(rep.xx, 0.0, 1e-15);
    EXPECT_NEAR(rep.xy, 0.0, 1e-15) << "a plain periodic image would give r_12 = (-0.5, -3.05)";
    EXPECT_NEAR(o.max_overlap, 0.05, 1e-12);
}

TEST(UnitFrameStatistics, AFrameWithoutPairsIsRefused) {
    dem::Frame f = frameOf({{1.0, 1.0}}, {});
    f.pairs.reset();
    EXPECT_THROW(dem::analysis::frameObservables(f, 0.0, 1), std::invalid_argument);
}

// Three contacts of F_n = 1, 2, 3 (mean 2) and a shell pair, mu = 0.5: F_n / <F_n> = 0.5, 1, 1.5;
// the third contact's |F_t| = mu F_n = 1.5 is at the Coulomb limit, the others (0.1, 0) are not.
TEST(UnitFrameStatistics, ContactForcePdfsAndCoulombFractionByHand) {
    const std::vector<dem::FramePair> pairs = {{1, 2, 0.9, 0.1, 0.1, 0.0},
                                               {1, 3, 2.0, 0.0, 0.0, 0.0},
                                               {1, 4, -0.01, 0.0, 0.0, 0.0},
                                               {2, 3, 3.5, -0.5, 0.9, -1.2}};
    const dem::Frame f = frameOf({{1, 1}, {2, 1}, {1, 2}, {3, 3}}, pairs);
    dem::analysis::ContactDistributions c(0.5);
    dem::analysis::FrameWindow w;
    w.frames = {0};
    c.prepare(w);
    c.frame(f, 0.0);
    EXPECT_EQ(c.contacts(), std::vector<double>{3.0});
    EXPECT_EQ(c.shellPairs(), std::vector<double>{1.0});
    ASSERT_EQ(c.coulombFractions().size(), 1u);
    EXPECT_DOUBLE_EQ(c.coulombFractions()[0], 1.0 / 3.0);
    const auto& h = c.normal();
    EXPECT_EQ(h.total, 3.0);
    auto binOf = [&h](double v) { return static_cast<std::size_t>((v - h.lo) / h.width()); };
    EXPECT_EQ(h.counts[binOf(0.5 + 1e-9)], 1.0);
    EXPECT_EQ(h.counts[binOf(1.0 + 1e-9)], 1.0);
    EXPECT_EQ(h.counts[binOf(1.5 + 1e-9)], 1.0);
    const auto& t = c.tangential(); // |F_t| / 2 = 0.05, 0, 0.75
    EXPECT_EQ(t.counts[static_cast<std::size_t>(0.05 / t.width())], 1.0);
    EXPECT_EQ(t.counts[0], 1.0);
    EXPECT_EQ(t.counts[static_cast<std::size_t>(0.75 / t.width() + 1e-9)], 1.0);
    EXPECT_EQ(c.normalByPairType(0).total, 3.0) << "all species 1";
}

} // namespace

// indexOfId: the storage index of an id, by offset where the ids are contiguous (as dem-sim writes
// them) and by search where they are not; an id the frame does not hold is refused either way.
TEST(UnitFrameStatistics, IndexOfIdContiguousAndNot) {
    dem::Frame contiguous, gaps;
    contiguous.particles.id = {3, 4, 5, 6};
    gaps.particles.id = {1, 2, 5, 9};
    for (std::size_t i = 0; i < 4; ++i) {
        EXPECT_EQ(dem::analysis::indexOfId(contiguous, contiguous.particles.id[i]), i);
        EXPECT_EQ(dem::analysis::indexOfId(gaps, gaps.particles.id[i]), i);
    }
    for (std::int64_t missing : {2, 7})
        EXPECT_THROW(dem::analysis::indexOfId(contiguous, missing), std::invalid_argument);
    for (std::int64_t missing : {0, 3, 8, 10})
        EXPECT_THROW(dem::analysis::indexOfId(gaps, missing), std::invalid_argument);
}
