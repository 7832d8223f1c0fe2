// The coarse-grained profiles across y (libanalysis/profile): the kernel's closed forms against
// quadrature; the fine grid's linear assignment of points and branch segments (total and first
// moment kept, the segment's weights the integral of the hat functions along it), and a
// particle's cell fractions within the stated discretisation bound of the exact ones; one
// particle's densities and their periodic images with the Lees-Edwards velocity jump; a pair's
// contact stress along its branch vector, whose y-integral is the virial stress exactly, across
// the y boundary too; the kinetic stress about the kernel velocity; affine flow on a lattice
// commensurate with the cells (exact) and incommensurate (within the kernel's aliasing bound plus
// the discretisation bound); the shear-band widths. Hand-built frames, no files.
#include "libanalysis/profile/coarse_grain.hpp"
#include "libanalysis/profile/shear_profile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

namespace {

using dem::analysis::GaussianKernel;
using dem::analysis::ShearProfile;

struct Disk {
    double x, y, vx = 0.0, vy = 0.0, omega = 0.0, torque = 0.0, mass = 1.0, radius = 0.5;
};

dem::Frame makeFrame(double lx, double ly, double offset, double shear_velocity,
                     const std::vector<Disk>& disks) {
    dem::Frame f;
    f.lx = lx;
    f.ly = ly;
    f.offset = offset;
    f.shear_velocity = shear_velocity;
    dem::Particles& p = f.particles;
    p.resize(disks.size());
    for (std::size_t i = 0; i < disks.size(); ++i) {
        const Disk& d = disks[i];
        p.id[i] = static_cast<std::int64_t>(i);
        p.type[i] = 1;
        p.radius[i] = d.radius;
        p.mass[i] = d.mass;
        p.x[i] = d.x;
        p.y[i] = d.y;
        p.vx[i] = d.vx;
        p.vy[i] = d.vy;
        p.omega[i] = d.omega;
        p.torque[i] = d.torque;
    }
    f.pressure.assign(disks.size(), 0.0);
    return f;
}

ShearProfile profileOf(const std::vector<dem::Frame>& frames, double width, std::size_t cells) {
    ShearProfile s(width, cells);
    s.prepare(dem::analysis::FrameWindow{});
    for (const auto& f : frames)
        s.frame(f, 0.0);
    s.conclude();
    return s;
}

double magnitude(const dem::StressTensor& t) {
    return std::sqrt(t.xx * t.xx + t.xy * t.xy + t.yx * t.yx + t.yy * t.yy);
}
double distance(const dem::StressTensor& a, const dem::StressTensor& b) {
    return magnitude({a.xx - b.xx, a.yy - b.yy, a.xy - b.xy, a.yx - b.yx});
}
/// The integral over y of a profile of cell averages.
dem::StressTensor integral(const std::vector<dem::StressTensor>& cells, double h) {
    dem::StressTensor t;
    for (const auto& c : cells) {
        t.xx += c.xx * h;
        t.yy += c.yy * h;
        t.xy += c.xy * h;
        t.yx += c.yx * h;
    }
    return t;
}

/// Midpoint quadrature of g over [a, b] in n pieces.
template <class G> double integrate(const G& g, double a, double b, int n = 200000) {
    const double h = (b - a) / n;
    double s = 0.0;
    for (int k = 0; k < n; ++k)
        s += g(a + (k + 0.5) * h);
    return s * h;
}

TEST(UnitProfileKernel, ClosedFormsMatchQuadrature) {
    const GaussianKernel k(0.7);
    EXPECT_DOUBLE_EQ(k.cutoff(), 2.1);
    EXPECT_NEAR(integrate([&](double u) { return k.density(u); }, -3.0, 3.0), 1.0, 1e-10);
    EXPECT_EQ(k.density(2.1), 0.0);
    EXPECT_EQ(k.cumulative(-2.1), 0.0);
    EXPECT_EQ(k.cumulative(2.1), 1.0);
    for (double u : {-1.9, -0.8, 0.0, 0.3, 1.7})
        EXPECT_NEAR(k.cumulative(u), integrate([&](double t) { return k.density(t); }, -2.1, u),
                    1e-10);
    // The constants of the error bounds: max |psi'|, max |psi''| and psi at the cutoff, by a scan.
    double slope = 0.0, curvature = 0.0;
    for (int q = -2099; q <= 2099; ++q) {
        const double u = q * 1e-3, e = 1e-4;
        slope = std::max(slope, std::fabs(k.density(u + e) - k.density(u - e)) / (2.0 * e));
        curvature =
            std::max(curvature,
                     std::fabs(k.density(u + e) - 2.0 * k.density(u) + k.density(u - e)) / (e * e));
    }
    EXPECT_NEAR(k.maxSlope(), slope, 1e-6 * slope);
    EXPECT_NEAR(k.maxCurvature(), curvature, 1e-5 * curvature);
    EXPECT_NEAR(k.edge(), k.density(2.1 - 1e-12), 1e-12);
}

using dem::analysis::FineGrid;

/// The weights a deposit gives, as (line node, weight) with the line node a + image * nodes.
template <class Deposit>
std::vector<std::pair<std::int64_t, double>> weightsOf(const FineGrid& g, const Deposit& deposit) {
    std::vector<std::pair<std::int64_t, double>> out;
    deposit([&](std::size_t a, std::int64_t image, double w) {
        out.emplace_back(static_cast<std::int64_t>(a) + image * static_cast<std::int64_t>(g.nodes),
                         w);
    });
    return out;
}

TEST(UnitProfileFineGrid, DepositsKeepTheTotalAndTheFirstMoment) {
    const FineGrid g{-1.0, 5.0, 40, 4}; // h_f = 0.125
    const double h = g.spacing();
    auto hat = [&](std::int64_t a, double y) {
        return std::max(0.0, 1.0 - std::fabs(y - g.node(a)) / h);
    };
    for (double y : {-1.0, -0.93, 1.3, 3.99, 4.2}) { // 4.2: past the top, node 0 of the image
        const auto w =
            weightsOf(g, [&](const auto& add) { dem::analysis::depositPoint(g, y, add); });
        double total = 0.0, moment = 0.0;
        for (const auto& [a, x] : w) {
            total += x;
            moment += x * g.node(a);
            EXPECT_NEAR(x, hat(a, y), 1e-14) << y;
        }
        EXPECT_NEAR(total, 1.0, 1e-15);
        EXPECT_NEAR(moment, y, 1e-14);
    }
    // A segment's weights are the hat functions averaged along it (quadrature), their total 1 and
    // their first moment its midpoint; a tiny one gives the point weights at its midpoint.
    for (double r : {1.1, -0.61, 0.05, 0.3, -2e-9}) {
        for (double y : {-0.97, 0.5, 3.9}) {
            const auto w =
                weightsOf(g, [&](const auto& add) { dem::analysis::depositSegment(g, y, r, add); });
            double total = 0.0, moment = 0.0;
            for (const auto& [a, x] : w) {
                total += x;
                moment += x * g.node(a);
                const double mean =
                    integrate([&](double s) { return hat(a, y + s * r); }, 0.0, 1.0, 100000);
                EXPECT_NEAR(x, mean, 1e-9) << "y " << y << " r " << r << " node " << a;
            }
            EXPECT_NEAR(total, 1.0, 1e-14);
            EXPECT_NEAR(moment, y + 0.5 * r, 1e-14);
        }
    }
}

TEST(UnitProfileFineGrid, CellFractionsWithinTheStatedBound) {
    // A lone disk swept across a few cells: its discretised fraction in each cell (rho h lx / m)
    // against the exact Phi(e_{k+1} - y) - Phi(e_k - y), within fractionErrorBound; the bound is
    // not vacuous: the worst error is a fair part of it.
    const double lx = 2.0, ly = 12.0, w = 0.9;
    const GaussianKernel k(w);
    for (std::size_t cells : {24u, 31u}) {
        const dem::analysis::ProfileGrid grid{0.0, ly, cells};
        const FineGrid fine = FineGrid::of(grid, w);
        ASSERT_LE(fine.spacing(), w / 16.0);
        ASSERT_EQ(fine.nodes, cells * fine.per_cell);
        const double bound = dem::analysis::fractionErrorBound(k, fine.spacing());
        double worst = 0.0;
        for (int q = 0; q < 200; ++q) {
            const double y = 5.0 + q * 0.01237;
            const auto s = profileOf({makeFrame(lx, ly, 0.0, 0.0, {{1.0, y}})}, w, cells);
            const double h = grid.spacing();
            for (std::size_t c = 0; c < cells; ++c) {
                const double exact = k.cumulative(grid.edge(static_cast<std::int64_t>(c) + 1) - y) -
                                     k.cumulative(grid.edge(static_cast<std::int64_t>(c)) - y);
                worst = std::max(worst, std::fabs(s.massDensity()[c] * h * lx - exact));
            }
        }
        EXPECT_LE(worst, bound) << cells;
        EXPECT_GE(worst, 0.2 * bound) << cells;
        std::printf("cells %zu: h_f/w %.4f, worst fraction error %.3g, bound %.3g\n", cells,
                    fine.spacing() / w, worst, bound);
    }
}

TEST(UnitProfileSingleParticle, DensitiesIntegrateAndWrapWithTheVelocityJump) {
    // One disk 0.5 below the top: its kernel (c = 3) reaches 2.5 past the top (and h_f = 1/16
    // more through its nodes), into the bottom cells, where its image of the cell below moves
    // with vx - u.
    const double lx = 5.0, ly = 10.0, u = 0.3;
    const Disk d{1.0, 9.5, 0.2, -0.1, 0.05, -0.7, 2.0, 0.7};
    const auto s = profileOf({makeFrame(lx, ly, 1.2, u, {d})}, 1.0, 40);
    ASSERT_EQ(s.grid().cells, 40u);
    const double h = s.grid().spacing();
    double mass = 0.0, phi = 0.0;
    for (std::size_t k = 0; k < 40; ++k) {
        mass += s.massDensity()[k] * h * lx;
        phi += s.packingFraction()[k] / 40.0;
        const double y = s.grid().centre(k);
        if (y < 2.5) {
            EXPECT_NEAR(s.velocity()[k], d.vx - u, 1e-15) << y;
        } else if (y > 6.5) {
            EXPECT_NEAR(s.velocity()[k], d.vx, 1e-15) << y;
        } else if (y > 2.75 && y < 6.25) {
            EXPECT_EQ(s.massDensity()[k], 0.0) << y; // beyond the cutoff either way
            EXPECT_TRUE(std::isnan(s.velocity()[k]));
        }
        if (s.massDensity()[k] > 0.0) {
            EXPECT_NEAR(s.spin()[k], d.omega, 1e-15);
            EXPECT_NEAR(s.torqueRms()[k], std::fabs(d.torque), 1e-15);
        }
    }
    EXPECT_NEAR(mass, d.mass, 1e-14);
    EXPECT_NEAR(phi, std::numbers::pi * d.radius * d.radius / (lx * ly), 1e-15);
    // The kinetic stress of a lone disk: dv = (0, vy) about its own V_x.
    double kxx = 0.0, kyy = 0.0;
    for (const auto& k : s.kineticStress()) {
        kxx += k.xx * h;
        kyy += k.yy * h;
    }
    EXPECT_NEAR(kxx, 0.0, 1e-15);
    EXPECT_NEAR(kyy, -d.mass * d.vy * d.vy / lx, 1e-15);
    EXPECT_FALSE(s.hasContactStress());
    // Between the last node and the top (h_f = 1/16), the disk's weight on node 0 is its image a
    // period below, moving with vx - u, which the cells near the top see as vx again.
    Disk e = d;
    e.y = 9.98;
    const auto t = profileOf({makeFrame(lx, ly, 1.2, u, {e})}, 1.0, 40);
    for (std::size_t k = 0; k < 40; ++k) {
        const double y = t.grid().centre(k);
        if (y < 2.9) {
            EXPECT_NEAR(t.velocity()[k], e.vx - u, 1e-15) << y;
        } else if (y > 7.1) {
            EXPECT_NEAR(t.velocity()[k], e.vx, 1e-15) << y;
        }
    }
}

TEST(UnitProfileKinetic, StressAboutTheKernelVelocityAtEachParticle) {
    // Two disks 1.5 apart across the y boundary, off the fine nodes: each sees the other's image,
    // which carries the velocity jump. V_x at a disk is the kernel's mass-weighted mean there.
    const double lx = 4.0, ly = 12.0, u = 0.6;
    const GaussianKernel k(1.0);
    const Disk a{0.5, 11.53, 0.1, 0.02, 0, 0, 1.0}, b{2.5, 1.03, -0.2, -0.03, 0, 0, 1.96};
    const dem::Frame f = makeFrame(lx, ly, 0.0, u, {a, b});
    const FineGrid fine = FineGrid::of({0.0, ly, 48}, 1.0);
    const auto v = dem::analysis::velocityAtParticles(f, k, fine);
    const double wa = k.density(0.0), wab = k.density(1.5);
    // At a (top), b's image lies a period above and moves with vb + u; at b, a's image lies a
    // period below and moves with va - u.
    const double va =
        (a.mass * a.vx * wa + b.mass * (b.vx + u) * wab) / (a.mass * wa + b.mass * wab);
    const double vb =
        (b.mass * b.vx * wa + a.mass * (a.vx - u) * wab) / (b.mass * wa + a.mass * wab);
    // The discretised kernel is within d of psi at both distances (no node pair near the
    // cutoff), so V moves by at most d sum m |v - V| / (sum m psi - d sum m).
    const double d = dem::analysis::pointErrorBound(k, fine.spacing());
    const double ma = a.mass, mb = b.mass;
    const double tol_a = d * (ma * std::fabs(a.vx - va) + mb * std::fabs(b.vx + u - va)) /
                         (ma * wa + mb * wab - d * (ma + mb));
    const double tol_b = d * (mb * std::fabs(b.vx - vb) + ma * std::fabs(a.vx - u - vb)) /
                         (mb * wa + ma * wab - d * (ma + mb));
    EXPECT_NEAR(v[0], va, tol_a);
    EXPECT_NEAR(v[1], vb, tol_b);
    std::printf("V_x at the disks: off by %.3g and %.3g (bounds %.3g, %.3g)\n", v[0] - va,
                v[1] - vb, tol_a, tol_b);
    // The kinetic stress about these V's integrates to the exact sum: deposits keep the total.
    const auto s = profileOf({f}, 1.0, 48);
    const dem::StressTensor total = integral(s.kineticStress(), s.grid().spacing());
    const double dax = a.vx - v[0], dbx = b.vx - v[1];
    dem::StressTensor expected;
    expected.xx = -(a.mass * dax * dax + b.mass * dbx * dbx) / lx;
    expected.yy = -(a.mass * a.vy * a.vy + b.mass * b.vy * b.vy) / lx;
    expected.xy = expected.yx = -(a.mass * dax * a.vy + b.mass * dbx * b.vy) / lx;
    EXPECT_LT(distance(total, expected), 1e-15);
}

TEST(UnitProfileContact, IntegralIsTheVirialStressAcrossTheBoundaryToo) {
    const double lx = 6.0, ly = 8.0, offset = 1.5;
    // 0-1 in contact inside the box; 2-3 across the y boundary: 2 near the top, 3 near the bottom,
    // seen through the cell above shifted by the offset.
    std::vector<Disk> disks = {{2.0, 4.0}, {2.8, 4.5}, {1.0, 7.8}, {0.2, 0.3}};
    dem::Frame f = makeFrame(lx, ly, offset, 0.1, disks);
    f.pairs = std::vector<dem::FramePair>{{0, 1, 0.02, -0.003, 0.004, -0.001},
                                          {2, 3, 0.05, 0.001, -0.002, 0.006}};
    // r_01 = (2.0 - 2.8, 4.0 - 4.5); r_23: dy = 7.5 > ly/2 -> -0.5 and dx = 0.8 - 1.5.
    const double r[2][2] = {{-0.8, -0.5}, {-0.7, -0.5}};
    dem::StressTensor expected;
    for (std::size_t q = 0; q < 2; ++q) {
        const dem::FramePair& pr = (*f.pairs)[q];
        const double rx = r[q][0], ry = r[q][1], norm = std::hypot(rx, ry);
        const double fn = (pr.normal_conservative + pr.normal_dissipative) / norm;
        const double fx = fn * rx + pr.tangential_x, fy = fn * ry + pr.tangential_y;
        // the paper's sigma_ab = -sum r_a F_b, per unit length of x
        expected.xx -= rx * fx / lx;
        expected.xy -= rx * fy / lx;
        expected.yx -= ry * fx / lx;
        expected.yy -= ry * fy / lx;
    }
    for (std::size_t cells : {16u, 37u, 160u}) {
        const auto s = profileOf({f}, 0.8, cells);
        ASSERT_TRUE(s.hasContactStress());
        const dem::StressTensor total = integral(s.contactStress(), s.grid().spacing());
        EXPECT_LT(distance(total, expected), 1e-15 * magnitude(expected)) << cells << " cells";
        // The mean over the cells is the box's virial stress -sum r F^T / (lx ly).
        double mean = 0.0;
        for (const auto& t : s.contactStress())
            mean += t.xy / static_cast<double>(cells);
        EXPECT_NEAR(mean, expected.xy / ly, 1e-17);
    }
    // The boundary pair alone: its stress lies within c + h_f (its end nodes) of its segment,
    // [7.8 - c, 8.3 + c] folded, and nowhere else: no cell whose centre is h / 2 beyond.
    dem::Frame g = f;
    g.pairs = std::vector<dem::FramePair>{(*f.pairs)[1]};
    const auto s = profileOf({g}, 0.8, 80);
    const double reach = 2.4 + FineGrid::of(s.grid(), 0.8).spacing() + 0.5 * s.grid().spacing();
    for (std::size_t k = 0; k < 80; ++k) {
        const double y = s.grid().centre(k);
        const bool reached = y > 7.8 - reach || y < 0.3 + reach;
        if (!reached) {
            EXPECT_EQ(magnitude(s.contactStress()[k]), 0.0) << y;
        }
    }
    EXPECT_GT(magnitude(s.contactStress()[0]), 0.0); // the bottom cell: the part past the top
}

TEST(UnitProfileContact, ALongVerticalBranchCarriesItsTractionUniformly) {
    // A narrow kernel along a branch of length 3 in y: between the ends sigma_yx is the traction
    // -r_y F_x / (lx |r_y|), the x-force across each line y = const that the branch crosses.
    const double lx = 2.0, ly = 10.0;
    dem::Frame f = makeFrame(lx, ly, 0.0, 0.0, {{1.0, 6.5}, {1.0, 3.5}});
    f.pairs = std::vector<dem::FramePair>{{0, 1, 0.0, 0.0, 0.03, 0.0}}; // F on 0: +x, r_01 = +3 y
    const auto s = profileOf({f}, 0.05, 200);
    for (std::size_t k = 0; k < 200; ++k) {
        const double y = s.grid().centre(k), syx = s.contactStress()[k].yx;
        if (y > 3.75 && y < 6.25) {
            EXPECT_NEAR(syx, -3.0 * 0.03 / (lx * 3.0), 1e-15) << y;
        } else if (y < 3.3 || y > 6.7) {
            EXPECT_EQ(syx, 0.0) << y;
        }
        EXPECT_EQ(s.contactStress()[k].xy, 0.0); // r_x = 0
    }
}

/// A lattice of layers spacing a in y (3 disks each, spread in x), vx = rate (y - y_mid).
dem::Frame affineLattice(double lx, double ly, double a, double rate, double y0) {
    std::vector<Disk> disks;
    const int layers = static_cast<int>(std::lround(ly / a));
    for (int n = 0; n < layers; ++n)
        for (int q = 0; q < 3; ++q) {
            const double y = y0 + n * a;
            disks.push_back({(q + 0.5 * (n % 2)) * lx / 3.0, y, rate * (y - 0.5 * ly), 0.0, 0.0,
                             0.0, 1.0, 0.3});
        }
    return makeFrame(lx, ly, 0.0, rate * ly, disks);
}

TEST(UnitProfileAffine, CommensurateLatticeGivesTheLinearProfileExactly) {
    // Layers at every cell centre: shifting by a cell maps lattice and cells onto themselves, so
    // phi is uniform and V_x = rate (y - ly/2) to round-off, wrap included.
    const double lx = 3.0, ly = 10.0, rate = 0.01;
    const auto s = profileOf({affineLattice(lx, ly, 0.5, rate, 0.25)}, 1.0, 0);
    ASSERT_EQ(s.grid().cells, 20u); // the default: spacing w / 2
    const double phi = 3.0 * std::numbers::pi * 0.09 / (lx * 0.5);
    for (std::size_t k = 0; k < 20; ++k) {
        const double y = s.grid().centre(k);
        EXPECT_NEAR(s.packingFraction()[k], phi, 1e-14) << y;
        EXPECT_NEAR(s.velocity()[k], rate * (y - 0.5 * ly), 1e-16) << y;
        EXPECT_NEAR(s.shearRate()[k], rate, 1e-14) << y;
        EXPECT_LT(magnitude(s.kineticStress()[k]), 1e-18) << y; // every disk moves with V_x
    }
    const double h = s.grid().spacing();
    EXPECT_NEAR(dem::analysis::bandWidth(s.velocity(), h, rate * ly, 0.5), 0.5 * ly, 1e-12);
    EXPECT_NEAR(dem::analysis::bandWidth(s.velocity(), h, rate * ly, 0.9), 0.9 * ly, 1e-12);
}

/// Bounds on the Fourier transform of the cell-averaged kernel K = psi * box(h), from the
/// truncated Gaussian: |psi^(k)| <= (e^{-k^2 w^2/2} + 4 g(c)/k) / E and |psi^'(k)| <= (w^2 k
/// e^{-k^2 w^2/2} + 4 c g(c)/k) / E (the cut tails integrated by parts), g the untruncated
/// Gaussian, E = erf(3/sqrt 2); the box gives sinc(k h / 2).
struct AliasingBound {
    double density = 0.0;  ///< bound on |rho / mean - 1| for layers of spacing a
    double velocity = 0.0; ///< bound on |V_x - rate (y - y_mid)| / rate
};
AliasingBound aliasingBound(double w, double h, double a) {
    const double c = 3.0 * w, E = std::erf(3.0 / std::numbers::sqrt2);
    const double gc = std::exp(-4.5) / (std::sqrt(2.0 * std::numbers::pi) * w);
    AliasingBound b;
    for (int m = 1; m < 100000; ++m) {
        const double k = 2.0 * std::numbers::pi * m / a, x = 0.5 * k * h;
        const double gauss = std::exp(-0.5 * k * k * w * w);
        const double p0 = (gauss + 4.0 * gc / k) / E,
                     p1 = (w * w * k * gauss + 4.0 * c * gc / k) / E;
        const double s0 = std::min(1.0, 1.0 / x),
                     s1 = 0.5 * h * std::min(x / 3.0, (x + 1.0) / (x * x));
        b.density += 2.0 * p0 * s0;
        b.velocity += 2.0 * (p1 * s0 + p0 * s1);
    }
    b.velocity /= 1.0 - b.density;
    return b;
}

TEST(UnitProfileAffine, IncommensurateLatticeWithinTheKernelsAliasingBound) {
    // Layers 0.9 apart on 23 cells of 0.391: the Gaussian cut at 3w leaves the lattice's
    // periodicity in phi and V_x at the level its Fourier transform allows (for the exact cell
    // averages), and the fine grid moves each cell's value from the exact one by at most the
    // fraction bound eps times the particles that reach the cell.
    const double lx = 3.0, ly = 9.0, rate = 0.02, a = 0.9;
    const dem::Frame f = affineLattice(lx, ly, a, rate, 0.1);
    const auto s = profileOf({f}, 1.0, 23);
    const GaussianKernel kernel(1.0);
    const double h = s.grid().spacing(), hf = FineGrid::of(s.grid(), 1.0).spacing();
    const double eps = dem::analysis::fractionErrorBound(kernel, hf);
    const AliasingBound bound = aliasingBound(1.0, h, a);
    ASSERT_LT(bound.density, 0.01);
    const double phi = 3.0 * std::numbers::pi * 0.09 / (lx * a), u = f.shear_velocity;
    const dem::Particles& p = f.particles;
    double worst_phi = 0.0, worst_v = 0.0, disc_phi = 0.0, disc_v = 0.0;
    for (std::size_t k = 0; k < 23; ++k) {
        const double y = s.grid().centre(k);
        const double e0 = s.grid().edge(static_cast<std::int64_t>(k)), e1 = e0 + h;
        // The exact cell averages, images t = -1, 0, 1 moving with vx + t u.
        double area = 0.0, mass = 0.0, momentum = 0.0, reached_area = 0.0;
        std::vector<std::pair<double, double>> reached; // (mass, velocity)
        for (std::size_t i = 0; i < p.size(); ++i)
            for (int t = -1; t <= 1; ++t) {
                const double yi = p.y[i] + t * ly, vi = p.vx[i] + t * u;
                const double frac = kernel.cumulative(e1 - yi) - kernel.cumulative(e0 - yi);
                const double ai = std::numbers::pi * p.radius[i] * p.radius[i];
                area += ai * frac;
                mass += p.mass[i] * frac;
                momentum += p.mass[i] * vi * frac;
                if (std::fabs(yi - y) < kernel.cutoff() + 0.5 * h + hf) {
                    reached_area += ai;
                    reached.emplace_back(p.mass[i], vi);
                }
            }
        const double phi_exact = area / (lx * h), v_exact = momentum / mass;
        double spread = 0.0;
        for (const auto& [m, v] : reached)
            spread += m * std::fabs(v - v_exact);
        const double tol_phi = eps * reached_area / (lx * h);
        const double tol_v = eps * spread / (s.massDensity()[k] * lx * h);
        EXPECT_LE(std::fabs(s.packingFraction()[k] - phi_exact), tol_phi) << y;
        EXPECT_LE(std::fabs(s.velocity()[k] - v_exact), tol_v) << y;
        disc_phi = std::max(disc_phi, tol_phi / phi);
        disc_v = std::max(disc_v, tol_v / rate);
        worst_phi = std::max(worst_phi, std::fabs(s.packingFraction()[k] / phi - 1.0));
        worst_v = std::max(worst_v, std::fabs(s.velocity()[k] - rate * (y - 0.5 * ly)) / rate);
    }
    EXPECT_LE(worst_phi, bound.density + disc_phi);
    EXPECT_LE(worst_v, bound.velocity + disc_v);
    double mean_rate = 0.0;
    for (double g : s.shearRate())
        mean_rate += g / 23.0;
    EXPECT_NEAR(mean_rate, rate, 1e-15); // central differences telescope to u / ly
    std::printf("aliasing: phi %.3g (bound %.3g + fine grid %.3g), V_x %.3g d0 (bound %.3g + fine "
                "grid %.3g)\n",
                worst_phi, bound.density, disc_phi, worst_v, bound.velocity, disc_v);
}

TEST(UnitProfileBands, WidthsOfTheBandsThatCarryTheJump) {
    // V_x flat outside [8.25, 11.75] and linear inside: the narrowest band with half the jump is
    // half the shear band; kinks at cell centres, so linear interpolation is exact.
    const double ly = 20.0, h = 0.5, u = 2.0;
    std::vector<double> v(40);
    for (std::size_t k = 0; k < 40; ++k) {
        const double y = (k + 0.5) * h;
        v[k] = u * std::clamp((y - 8.25) / 3.5, 0.0, 1.0) - 0.5 * u;
    }
    EXPECT_NEAR(dem::analysis::bandWidth(v, h, u, 0.5), 1.75, 1e-12);
    EXPECT_NEAR(dem::analysis::bandWidth(v, h, u, 0.9), 3.15, 1e-12);
    for (double& x : v)
        x = -x; // the same band, sheared the other way
    EXPECT_NEAR(dem::analysis::bandWidth(v, h, -u, 0.5), 1.75, 1e-12);
    EXPECT_TRUE(std::isnan(dem::analysis::bandWidth(v, h, 0.0, 0.5)));
    (void)ly;
}

TEST(UnitProfileWindow, TheWindowAveragesDensitiesAndTakesVelocityAsTheirRatio) {
    // Two frames, one disk at the same place: V_x is <j_x> / <rho>, mass weighted over frames.
    const Disk a{1.0, 5.0, 0.3, 0, 0, 0, 1.0}, b{1.0, 5.0, -0.1, 0, 0, 0, 3.0};
    const auto s = profileOf(
        {makeFrame(4.0, 10.0, 0.0, 0.0, {a}), makeFrame(4.0, 10.0, 0.0, 0.0, {b})}, 1.0, 20);
    EXPECT_EQ(s.frames(), 2u);
    EXPECT_NEAR(s.velocity()[10], (0.3 * 1.0 - 0.1 * 3.0) / 4.0, 1e-16);
    EXPECT_NEAR(dem::analysis::relativeSpread({1.0, 3.0}), 0.5, 1e-15);
    ShearProfile t(1.0, 20);
    t.prepare(dem::analysis::FrameWindow{});
    t.frame(makeFrame(4.0, 10.0, 0.0, 0.0, {a}), 0.0);
    EXPECT_THROW(t.frame(makeFrame(4.0, 11.0, 0.0, 0.0, {a}), 0.0), std::invalid_argument);
}

} // namespace
