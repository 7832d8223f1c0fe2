// The spatial correlations of libanalysis/corr: the FFT grid pair sums against direct O(N^2) pair
// sums (zero and non-zero Lees-Edwards offsets), the radial C(r) against a direct pair sum by real
// distance within the grid's bound, hand cases of 2 to 4 disks (a pair across the sheared
// boundary, sgn(0) = 0), and the network shells, whose first is the engine's C_tau.
#include "dem_test_support.hpp"

#include "libanalysis/corr/grid_correlation.hpp"
#include "libanalysis/corr/network_correlation.hpp"
#include "libanalysis/corr/spatial_correlation.hpp"
#include "libdem/core/lees_edwards_box.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>

namespace {

using dem::analysis::CorrelationField;
using dem::analysis::CorrelationOptions;
using dem::analysis::ShearedGrid;
using dem::analysis::SpatialCorrelation;

/// N random points of an lx by ly box at the origin, with random spins, torques and velocities.
dem::Frame randomFrame(std::size_t n, double lx, double ly, double offset, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0), v(-1.0, 1.0);
    dem::Frame f;
    f.lx = lx;
    f.ly = ly;
    f.offset = offset;
    f.shear_velocity = 0.1 * ly;
    f.particles.resize(n);
    f.pressure.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        f.particles.id[i] = static_cast<std::int64_t>(i) + 1;
        f.particles.radius[i] = 0.5;
        f.particles.mass[i] = 1.0;
        f.particles.x[i] = u(rng) * lx;
        f.particles.y[i] = u(rng) * ly;
        f.particles.omega[i] = v(rng) + 0.3;
        f.particles.torque[i] = v(rng);
        f.particles.vx[i] = v(rng);
        f.particles.vy[i] = v(rng);
        f.pressure[i] = u(rng);
    }
    return f;
}

/// The nearest grid point of the test's own: xi = x - o y / Ly with o centred into [-Lx/2, Lx/2).
struct GridPoint {
    long a, b;
};
GridPoint nearest(const ShearedGrid& g, double x, double y, double offset) {
    double o = std::fmod(offset, g.lx);
    if (o < 0) o += g.lx;
    if (o >= 0.5 * g.lx) o -= g.lx;
    const double xi = x - o * y / g.ly;
    auto wrap = [](long k, long m) { return ((k % m) + m) % m; };
    return {wrap(std::lround(std::floor(xi / g.hx + 0.5)), static_cast<long>(g.mx)),
            wrap(std::lround(std::floor(y / g.hy + 0.5)), static_cast<long>(g.my))};
}

/// The direct O(N^2) grid pair sums: every ordered pair (i = j included) at its grid displacement.
dem::analysis::GridPairSums directGridSums(const dem::Frame& f, const ShearedGrid& g,
                                           const std::vector<std::vector<double>>& values) {
    dem::analysis::GridPairSums s{std::vector<double>(g.points(), 0.0),
                                  std::vector<double>(g.points(), 0.0)};
    const auto& p = f.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = 0; j < p.size(); ++j) {
            const GridPoint gi = nearest(g, p.x[i], p.y[i], f.offset);
            const GridPoint gj = nearest(g, p.x[j], p.y[j], f.offset);
            const long mx = static_cast<long>(g.mx), my = static_cast<long>(g.my);
            const auto k =
                static_cast<std::size_t>(((gi.b - gj.b + my) % my) * mx + (gi.a - gj.a + mx) % mx);
            for (const auto& v : values)
                s.ff[k] += v[i] * v[j];
            s.nn[k] += 1.0;
        }
    return s;
}

/// The field of the pass, mean removed, as the definition says (the test's own arithmetic).
std::vector<std::vector<double>> fluctuation(std::vector<std::vector<double>> values) {
    for (auto& v : values) {
        double m = 0.0;
        for (double x : v)
            m += x;
        m /= static_cast<double>(v.size());
        for (double& x : v)
            x -= m;
    }
    return values;
}

dem::LeesEdwardsBox boxOf(const dem::Frame& f) {
    dem::LeesEdwardsBox box(f.lx, f.ly, 0.0, 1.0);
    box.setOrigin(f.xlo, f.ylo);
    box.setReference(0, f.offset, 0.0);
    return box;
}

// Guards the FFT (plans, normalisation, the sheared deposit) against the direct pair sum binned by
// the same grid displacement: equal to round-off, for offsets 0, small, beyond Lx/2 and for a
// vector field.
TEST(UnitCorrGrid, FftPairSumsEqualTheDirectSumAtEveryGridDisplacement) {
    for (const double offset : {0.0, 1.234, 5.9, -2.2}) {
        const dem::Frame f = randomFrame(60, 7.3, 6.1, offset, 7);
        const ShearedGrid g = ShearedGrid::forBox(f.lx, f.ly, 0.37);
        ASSERT_EQ(g.mx, 20u); // ceil(7.3 / 0.37) = 20
        ASSERT_EQ(g.my, 18u); // ceil(6.1 / 0.37) = 17, a prime: the next size of factors <= 7
        dem::analysis::GridAutocorrelation fft(g);
        for (const CorrelationField field :
             {CorrelationField::Spin, CorrelationField::NonaffineVelocity}) {
            const auto values = dem::analysis::fieldValues(f, field);
            const auto mine = dem::analysis::gridPairSums(f, values, fft);
            const auto direct = directGridSums(f, g, values);
            double scale = 0.0;
            for (const auto& v : values)
                for (double x : v)
                    scale += x * x;
            for (std::size_t k = 0; k < g.points(); ++k) {
                EXPECT_EQ(mine.nn[k], direct.nn[k]) << "offset " << offset << ", point " << k;
                EXPECT_NEAR(mine.ff[k], direct.ff[k], 1e-12 * scale)
                    << "offset " << offset << ", point " << k;
            }
        }
    }
}

// Guards the use of the plans across frames: a second transform of the same instance gives the
// same sums (accumulators reset between results).
TEST(UnitCorrGrid, PlansAreReusedAcrossFrames) {
    const dem::Frame f = randomFrame(30, 5.0, 5.0, 1.0, 3), h = randomFrame(30, 5.0, 5.0, 2.0, 4);
    const ShearedGrid g = ShearedGrid::forBox(5.0, 5.0, 0.5);
    dem::analysis::GridAutocorrelation fft(g);
    const auto values = dem::analysis::fieldValues(f, CorrelationField::Torque);
    const auto first = dem::analysis::gridPairSums(f, values, fft);
    (void)dem::analysis::gridPairSums(h, dem::analysis::fieldValues(h, CorrelationField::Spin),
                                      fft);
    const auto again = dem::analysis::gridPairSums(f, values, fft);
    EXPECT_EQ(first.ff, again.ff);
    EXPECT_EQ(first.nn, again.nn);
}

// Guards the radial C(r) (binning by each frame's real displacement, the self terms removed, the
// frames pooled): (1) equal to a direct pair sum that bins each pair by the real length of its
// grid displacement; (2) within the grid's bound of a direct pair sum by real distance (the
// engine's minimum image): a pair's grid displacement differs from its real one by at most
// delta = sqrt((hx + s hy)^2 + hy^2), s = |o| / Ly, so per bin the pair sums differ by at most the
// |df_i . df_j| (the counts by the number) of the pairs within delta of the bin's edges.
TEST(UnitCorrRadial, FftRadialSumsMatchDirectPairSums) {
    const double lx = 9.7, ly = 8.9, cell = 0.31;
    const std::vector<double> offsets = {0.0, 2.71, 6.4};
    CorrelationOptions o;
    o.field = CorrelationField::NonaffineVelocity;
    o.cell = cell;
    o.dr = 0.5;
    SpatialCorrelation pass(o);
    pass.prepare({});
    std::vector<dem::Frame> frames;
    for (std::size_t k = 0; k < offsets.size(); ++k) {
        frames.push_back(randomFrame(80, lx, ly, offsets[k], 20 + k));
        pass.frame(frames.back(), 0.0);
    }
    const ShearedGrid& g = pass.grid();
    const std::size_t bins = pass.pairSum().size();
    ASSERT_EQ(bins, static_cast<std::size_t>(std::floor(0.5 * ly / 0.5)));
    std::vector<double> grid_sum(bins, 0.0), grid_count(bins, 0.0);
    std::vector<double> real_sum(bins, 0.0), real_count(bins, 0.0);
    std::vector<double> slack_sum(bins, 0.0), slack_count(bins, 0.0);
    double max_s = 0.0, square = 0.0, values = 0.0;
    for (const dem::Frame& f : frames) {
        const auto v = fluctuation(dem::analysis::fieldValues(f, o.field));
        const dem::LeesEdwardsBox box = boxOf(f);
        const double s = std::fabs(box.imageOffset()) / ly;
        max_s = std::max(max_s, s);
        const double delta = std::hypot(g.hx + s * g.hy, g.hy);
        const auto& p = f.particles;
        for (std::size_t i = 0; i < p.size(); ++i) {
            square += v[0][i] * v[0][i] + v[1][i] * v[1][i];
            values += 1.0;
            for (std::size_t j = 0; j < p.size(); ++j) {
                if (i == j) continue;
                const double prod = v[0][i] * v[0][j] + v[1][i] * v[1][j];
                // (1) by the grid displacement, the test's own arithmetic.
                const GridPoint gi = nearest(g, p.x[i], p.y[i], f.offset);
                const GridPoint gj = nearest(g, p.x[j], p.y[j], f.offset);
                long db = ((gi.b - gj.b) % static_cast<long>(g.my) + static_cast<long>(g.my)) %
                          static_cast<long>(g.my);
                if (2 * db >= static_cast<long>(g.my)) db -= static_cast<long>(g.my);
                const double dy = static_cast<double>(db) * g.hy;
                double dx = static_cast<double>(gi.a - gj.a) * g.hx + box.imageOffset() * dy / ly;
                dx -= lx * std::floor(dx / lx + 0.5);
                const double rg = std::hypot(dx, dy);
                if (rg < static_cast<double>(bins) * 0.5) {
                    grid_sum[static_cast<std::size_t>(rg / 0.5)] += prod;
                    grid_count[static_cast<std::size_t>(rg / 0.5)] += 1.0;
                }
                // (2) by the real distance.
                const dem::Separation sep = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
                const double r = std::hypot(sep.dx, sep.dy);
                for (std::size_t b = 0; b < bins; ++b) {
                    const double lo = 0.5 * static_cast<double>(b), hi = lo + 0.5;
                    if (r >= lo && r < hi) {
                        real_sum[b] += prod;
                        real_count[b] += 1.0;
                    }
                    if (std::fabs(r - lo) <= delta || std::fabs(r - hi) <= delta) {
                        slack_sum[b] += std::fabs(prod);
                        slack_count[b] += 1.0;
                    }
                }
            }
        }
    }
    EXPECT_NEAR(pass.meanSquare(), square / values, 1e-14);
    const double delta_x = g.hx + max_s * g.hy;
    const double trusted = std::min(0.5 * ly - g.hy, 0.5 * lx - delta_x);
    std::size_t checked = 0;
    for (std::size_t b = 0; b < bins; ++b) {
        EXPECT_EQ(pass.pairCount()[b], grid_count[b]) << "bin " << b;
        EXPECT_NEAR(pass.pairSum()[b], grid_sum[b], 1e-10) << "bin " << b;
        if (0.5 * static_cast<double>(b + 1) > trusted) continue;
        ++checked;
        EXPECT_LE(std::fabs(pass.pairCount()[b] - real_count[b]), slack_count[b]) << "bin " << b;
        EXPECT_LE(std::fabs(pass.pairSum()[b] - real_sum[b]), slack_sum[b] + 1e-10) << "bin " << b;
    }
    EXPECT_GE(checked, bins - 2);
}

/// A frame of disks of diameter 1 at the given positions with the given torques and spins.
dem::Frame handFrame(double lx, double ly, double offset,
                     const std::vector<std::array<double, 3>>& xy_value) {
    dem::Frame f;
    f.lx = lx;
    f.ly = ly;
    f.offset = offset;
    f.particles.resize(xy_value.size());
    f.pressure.assign(xy_value.size(), 0.0);
    for (std::size_t i = 0; i < xy_value.size(); ++i) {
        f.particles.id[i] = static_cast<std::int64_t>(i) + 1;
        f.particles.radius[i] = 0.5;
        f.particles.mass[i] = 1.0;
        f.particles.x[i] = xy_value[i][0];
        f.particles.y[i] = xy_value[i][1];
        f.particles.omega[i] = xy_value[i][2];
        f.particles.torque[i] = xy_value[i][2];
    }
    return f;
}

// Guards the Lees-Edwards handling by hand: two disks whose contact crosses y = ylo under an offset
// of 3.1 (Lx 10): the upper one's image below sits 1.2 away; their fluctuations +1 and -1 give
// C = -1 in that bin and no pair anywhere else. Treating the cell as an ordinary periodic box puts
// the pair 3.94 away.
TEST(UnitCorrHand, TwoDisksAcrossTheShearedBoundary) {
    const double lx = 10.0, ly = 10.0, offset = 3.1;
    // Disk 1 at (2, 0.4); disk 2 at (2.72 + offset, 9.44), whose image below, (x - offset,
    // y - Ly) = (2.72, -0.56), lies (0.72, -0.96) from disk 1: distance 1.2 (the plain periodic
    // image (5.82, -0.56) would lie 3.94 away).
    const dem::Frame f = handFrame(lx, ly, offset, {{2.0, 0.4, 2.0}, {2.72 + offset, 9.44, 0.0}});
    const dem::Separation s =
        boxOf(f).separation(f.particles.x[1], f.particles.y[1], f.particles.x[0], f.particles.y[0]);
    ASSERT_NEAR(std::hypot(s.dx, s.dy), 1.2, 1e-12);
    CorrelationOptions o;
    o.field = CorrelationField::Spin;
    o.cell = 0.05;
    o.dr = 0.25;
    o.map = true;
    SpatialCorrelation pass(o);
    pass.prepare({});
    pass.frame(f, 0.0);
    EXPECT_DOUBLE_EQ(pass.meanSquare(), 1.0); // fluctuations +1, -1
    const auto c = pass.correlation();
    for (std::size_t b = 0; b < c.size(); ++b) {
        if (b == 4) { // [1.0, 1.25)
            EXPECT_EQ(pass.pairCount()[b], 2.0);
            EXPECT_NEAR(c[b], -1.0, 1e-12);
        } else {
            EXPECT_EQ(pass.pairCount()[b], 0.0) << "bin " << b;
            EXPECT_TRUE(std::isnan(c[b])) << "bin " << b;
        }
    }
    // C(0) = 1 and C(r_1) = -1: the curve crosses 1/e at r = (1 - 1/e) / 2 * r_1, r_1 = 1.125.
    EXPECT_NEAR(pass.correlationLength(), 1.125 * (1.0 - std::exp(-1.0)) / 2.0, 1e-12);
    // The map: the two cells (+-dx, +-dy) of the pair, dx real within a cell.
    const ShearedGrid& g = pass.grid();
    const auto map = pass.mapCorrelation();
    std::size_t filled = 0;
    for (std::size_t row = 0; row < g.my; ++row)
        for (std::size_t col = 0; col < g.mx; ++col) {
            const double v = map[row * g.mx + col];
            if (std::isnan(v)) continue;
            ++filled;
            const double dx = (static_cast<double>(col) - static_cast<double>(g.mx / 2)) * g.hx;
            const double dy = (static_cast<double>(row) - static_cast<double>(g.my / 2)) * g.hy;
            // Each disk's grid point lies within (hx + s hy, hy) / 2 of it, s = offset / Ly, and
            // the row's shift is rounded to within hx / 2.
            EXPECT_NEAR(std::fabs(dx), 0.72, (1.5 + offset / ly) * g.hx);
            EXPECT_NEAR(std::fabs(dy), 0.96, 1.0 * g.hy);
            EXPECT_LT(dx * dy, 0.0) << "the pair lies along the diagonal dx dy < 0";
            EXPECT_NEAR(v, -1.0, 1e-12);
        }
    EXPECT_EQ(filled, 2u);
}

// Guards the pooling and the self term: three disks in a row 1.5 apart (spins 1, 0, -1, mean 0):
// the pairs at 1.5 have products 0 and 0, the pair at 3.0 has -1, <f^2> = 2/3.
TEST(UnitCorrHand, ThreeDisksInARow) {
    const dem::Frame f = handFrame(20.0, 20.0, 0.0, {{5, 5, 1.0}, {6.5, 5, 0.0}, {8, 5, -1.0}});
    CorrelationOptions o;
    o.field = CorrelationField::Spin;
    o.cell = 0.5;
    o.dr = 0.5;
    SpatialCorrelation pass(o);
    pass.prepare({});
    pass.frame(f, 0.0);
    pass.frame(f, 0.0); // the same frame twice: the same C, twice the pairs
    const auto c = pass.correlation();
    EXPECT_EQ(pass.pairCount()[3], 8.0); // 1.5: two pairs, both orders, two frames
    EXPECT_EQ(pass.pairCount()[6], 4.0); // 3.0
    EXPECT_NEAR(c[3], 0.0, 1e-12);
    EXPECT_NEAR(c[6], -1.0 / (2.0 / 3.0), 1e-12);
    EXPECT_EQ(pass.frames(), 2u);
}

// Guards the non-affine velocity: disks moving with the affine profile rate (y - y_mid) have no
// fluctuation, and the field's two components are the profile's remainder and vy.
TEST(UnitCorrHand, NonaffineVelocityRemovesTheAffineProfile) {
    dem::Frame f = handFrame(10.0, 8.0, 1.0, {{1, 1, 0}, {3, 5, 0}, {6, 7.5, 0}});
    f.ylo = -4.0;
    f.particles.y = {-3.0, 1.0, 3.5};
    f.shear_velocity = 0.2 * 8.0; // rate 0.2
    for (std::size_t i = 0; i < 3; ++i)
        f.particles.vx[i] = 0.2 * (f.particles.y[i] - 0.0) + (i == 1 ? 0.5 : 0.0);
    f.particles.vy = {0.0, 0.25, 0.0};
    const auto v = dem::analysis::fieldValues(f, CorrelationField::NonaffineVelocity);
    ASSERT_EQ(v.size(), 2u);
    EXPECT_NEAR(v[0][0], 0.0, 1e-15);
    EXPECT_NEAR(v[0][1], 0.5, 1e-15);
    EXPECT_NEAR(v[0][2], 0.0, 1e-15);
    EXPECT_EQ(v[1][1], 0.25);
}

dem::FramePair pair(std::int64_t i, std::int64_t j, double fc) {
    dem::FramePair q;
    q.id_i = i;
    q.id_j = j;
    q.normal_conservative = fc;
    return q;
}

// Guards the shells by hand, sgn(0) = 0 included: a chain 1-2-3-4 of contacts and an attractive
// pair 1-4; torques +, -, 0, +.
TEST(UnitCorrNetwork, ShellsOfAFourDiskChain) {
    dem::Frame f = handFrame(20, 20, 0, {{1, 1, 2.0}, {2, 1, -0.5}, {3, 1, 0.0}, {4, 1, 3.0}});
    f.pairs = std::vector<dem::FramePair>{pair(1, 2, 0.1), pair(1, 4, -1e-4), pair(2, 3, 0.2),
                                          pair(3, 4, 0.05)};
    const auto contacts = dem::analysis::torqueSignShells(f, 5);
    EXPECT_EQ(contacts.pairs[1], 3);
    EXPECT_DOUBLE_EQ(contacts.correlation(1), -1.0 / 3.0); // -1, 0, 0
    EXPECT_EQ(contacts.pairs[2], 2);
    EXPECT_DOUBLE_EQ(contacts.correlation(2), -0.5); // (1,3): 0, (2,4): -1
    EXPECT_EQ(contacts.pairs[3], 1);
    EXPECT_DOUBLE_EQ(contacts.correlation(3), 1.0); // (1,4)
    EXPECT_EQ(contacts.pairs[4], 0);
    EXPECT_TRUE(std::isnan(contacts.correlation(4)));
    const auto all = dem::analysis::torqueSignShells(f, 5, true); // a ring of four
    EXPECT_EQ(all.pairs[1], 4);
    EXPECT_DOUBLE_EQ(all.correlation(1), 0.0); // -1, 0, 0, +1
    EXPECT_EQ(all.pairs[2], 2);
    EXPECT_EQ(all.pairs[3], 0);
}

// Guards the refusal of frames without pairs (files before schema 1.5), in the pass too.
TEST(UnitCorrNetwork, FramesWithoutPairsAreRefused) {
    const dem::Frame f = handFrame(20, 20, 0, {{1, 1, 2.0}, {2, 1, -0.5}});
    try {
        (void)dem::analysis::torqueSignShells(f, 3);
        FAIL() << "no throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("no contact pairs (schema < 1.5)"), std::string::npos);
    }
    CorrelationOptions o;
    o.shells = 3;
    SpatialCorrelation optional(o);
    optional.prepare({});
    optional.frame(f, 0.0); // without require_pairs: no shells, no error
    EXPECT_EQ(optional.shellFrames(), 0u);
    o.require_pairs = true;
    SpatialCorrelation pass(o);
    pass.prepare({});
    EXPECT_THROW(pass.frame(f, 0.0), std::invalid_argument);
}

/// The contacts of a state by brute force (r < d_ij at the engine's minimum image), as a frame's
/// pairs with normal_conservative = kn (d - r) > 0; the shell of attraction left out.
std::vector<dem::FramePair> contactsOf(const dem::Particles& p, const dem::LeesEdwardsBox& box) {
    std::vector<dem::FramePair> pairs;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const dem::Separation s = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
            const double r = std::hypot(s.dx, s.dy), d = p.radius[i] + p.radius[j];
            if (r < d) pairs.push_back(pair(p.id[i], p.id[j], d - r));
        }
    return pairs;
}

// Guards shell 1 = the engine's sampled C_tau (eq. ctau) on the same state: a dense sheared
// packing under an offset of 0.3 Lx, so that contacts cross the sheared boundary, stepped until
// its frictional torques are set; the shells' contacts by brute force.
TEST(UnitCorrNetwork, FirstShellIsTheEnginesTorqueSignCorrelation) {
    double length = 0.0;
    dem::Particles start = demtest::denseLattice(12, length);
    dem::LeesEdwardsBox box(length, length, 1e-3, 2.5e-3);
    box.setReference(0, 0.3 * length, 0.0);
    dem::ContactParameters c = demtest::contactParameters(1.0, 1.0, 1.0, 1.0, 1e-3);
    dem::Simulation sim(start, box, c, demtest::settingsWithSkin(0.3));
    sim.setup(false);
    for (int k = 0; k < 40; ++k)
        sim.step(false);
    sim.recordPairs(true); // the pairs a frame stores (schema 1.5)
    sim.step(true);
    dem::Frame f;
    f.particles = sim.particles();
    f.lx = f.ly = length;
    f.offset = sim.box().offset();
    f.pairs = contactsOf(f.particles, sim.box());
    std::size_t across = 0;
    for (const dem::FramePair& q : *f.pairs)
        across += std::fabs(f.particles.y[q.id_i - 1] - f.particles.y[q.id_j - 1]) > 0.5 * length;
    ASSERT_GT(across, 3u) << "contacts must cross the sheared boundary";
    const auto shells = dem::analysis::torqueSignShells(f, 5);
    const double c_tau = sim.observables().torque_sign_correlation;
    ASSERT_TRUE(std::isfinite(c_tau));
    ASSERT_NE(c_tau, 0.0);
    EXPECT_EQ(shells.correlation(1), c_tau); // the same integers divided: the same bits
    EXPECT_EQ(2.0 * static_cast<double>(shells.pairs[1]) / static_cast<double>(f.particles.size()),
              sim.observables().coordination);
    EXPECT_GT(shells.pairs[5], 0);
    // The engine's own pairs, as a run file stores them, give the same shells (they add the
    // attractive shell, which the contacts leave out).
    dem::Frame stored = f;
    stored.pairs = sim.pairs();
    ASSERT_TRUE(stored.pairs.has_value());
    EXPECT_GT(stored.pairs->size(), f.pairs->size()) << "attractive pairs are stored too";
    const auto from_engine = dem::analysis::torqueSignShells(stored, 5);
    EXPECT_EQ(from_engine.pairs, shells.pairs);
    EXPECT_EQ(from_engine.sign_sum, shells.sign_sum);
}

} // namespace
