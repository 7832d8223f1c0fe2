#pragma once
// Coarse graining across the gradient direction y, after MercuryCG (Weinhart, Thornton, Luding &
// Bokhove, Granular Matter 14, 289 (2012); Weinhart et al., Powder Technol. 293, 138 (2016)):
// a particle's quantity is spread by a kernel psi(y - y_i), and a pair's contact stress along its
// branch vector, psi averaged over the segment from r_i to r_j. Fields are averaged along x,
// so the kernel is 1D in y (the 2D kernel integrated over x) and a field is a density per unit
// area: a particle contributes q psi(y - y_i) / lx.
//
// The profile is reported as cell averages on a periodic grid of n cells of width h = ly / n:
// the value of cell k is (1/h) times the integral of the kernel field over [ylo + k h,
// ylo + (k+1) h). The cell sums are then exact: sum_k h lx rho_k is the total mass and the mean
// of sigma_xy over the cells is the box's virial stress, to round-off, for any width and grid.
//
// Discretisation (FineGrid): every quantity is first assigned to the nodes y_a = ylo + a h_f of a
// fine periodic grid, h_f = h / s with s = ceil(kFineNodesPerWidth h / w) (so h_f <= w / 16 and
// every cell edge is a node), by linear (cloud-in-cell) weights: a point at y gives 1 - f and f
// to the nodes either side (f its fractional position), a branch segment its uniform line
// measure through the same weights integrated along it (depositSegment). A node then spreads as
// a point would, exactly: into cell k the fraction Phi(e_{k+1} - y_a) - Phi(e_k - y_a) (Phi the
// kernel's cumulative, e the cell edges), and a point value at a node y_b by psi(y_b - y_a). Each
// particle's and each pair's total weight stays 1 (to round-off), so the cell sums above stay
// exact. A particle's fraction in a cell is then the linear interpolant, between nodes, of the
// exact fraction G(y_i) = Phi(e_{k+1} - y_i) - Phi(e_k - y_i); G'' is psi' at two points and G has
// kinks of slope jump psi(c) where an edge lies at +-c, so
//     |fraction - G(y_i)| <= h_f^2 max|psi'| / 4 + h_f psi(c) / 2
//                          = 0.0607 (h_f / w)^2 + 0.00222 (h_f / w)   (3.8e-4 at h_f = w / 16),
// in units of the particle's total weight (fractionErrorBound). Point values (V_x at a particle)
// interpolate linearly between nodes: the kernel between two particles is the bilinear
// interpolant of psi(y_i - y_j) on the node pairs, within h_f^2 max|psi''| / 4 = 0.1 (h_f/w)^2 / w
// of psi where no node pair between them straddles the cutoff, within psi(c) where one does
// (pointErrorBound).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dem::analysis {

/// The Gaussian of standard deviation w cut off at c = 3 w and normalised on [-c, c] (MercuryCG's
/// default kernel): psi(u) = exp(-u^2 / 2w^2) / (sqrt(2 pi) w erf(3 / sqrt 2)) for |u| < c, else 0.
/// Units: 1/d0 for psi, d0 for w and the arguments.
class GaussianKernel {
public:
    static constexpr double kCutoffWidths = 3.0;

    explicit GaussianKernel(double width);
    double width() const { return w_; }
    double cutoff() const { return c_; }

    /// psi(u); integrates to 1 over u.
    double density(double u) const;
    /// Phi(u) = integral of psi from -inf to u: exactly 0 for u <= -c and 1 for u >= c.
    double cumulative(double u) const;
    /// max |psi'| = psi(0) e^{-1/2} / w, at u = +-w.
    double maxSlope() const;
    /// max |psi''| = psi(0) / w^2, at u = 0.
    double maxCurvature() const;
    /// psi just inside the cutoff: the jump there.
    double edge() const;

private:
    double w_, c_, s_; ///< width, cutoff, sqrt(2) w
    double norm_;      ///< erf(c / s): the mass of the untruncated Gaussian inside the cutoff
};

/// The cells [ylo + k h, ylo + (k+1) h), k = 0 .. n-1, h = ly / n, of a profile across y.
struct ProfileGrid {
    double ylo = 0.0, ly = 1.0;
    std::size_t cells = 1;

    double spacing() const { return ly / static_cast<double>(cells); }
    double edge(std::int64_t k) const { return ylo + static_cast<double>(k) * spacing(); }
    double centre(std::size_t k) const { return ylo + (static_cast<double>(k) + 0.5) * spacing(); }
};

/// The fine nodes y_a = ylo + a h_f, a = 0 .. nodes-1, of a profile's grid: `per_cell` nodes a
/// cell, so that node a * per_cell is the cell edge e_a. Node a of the unwrapped line is node
/// a mod nodes of the box seen through the periodic image floor(a / nodes) (+1: a period above).
struct FineGrid {
    static constexpr double kFineNodesPerWidth = 16.0;

    double ylo = 0.0, ly = 1.0;
    std::size_t nodes = 1, per_cell = 1;

    /// per_cell = ceil(16 h / w): h_f = h / per_cell <= w / 16.
    static FineGrid of(const ProfileGrid& grid, double width);
    double spacing() const { return ly / static_cast<double>(nodes); }
    double node(std::int64_t a) const { return ylo + static_cast<double>(a) * spacing(); }
};

/// The bound above on |a particle's discretised cell fraction - the exact one|.
double fractionErrorBound(const GaussianKernel& kernel, double fine_spacing);
/// The bound above on |the discretised point kernel - psi| away from (at) the cutoff.
double pointErrorBound(const GaussianKernel& kernel, double fine_spacing, bool at_cutoff = false);

/// add(node, image, weight) for line node a: node a mod n of the box, seen through image
/// floor(a / n).
template <class Add>
void addToNode(const FineGrid& g, std::int64_t a, double weight, const Add& add) {
    const auto n = static_cast<std::int64_t>(g.nodes);
    if (a >= 0 && a < n) {
        add(static_cast<std::size_t>(a), std::int64_t{0}, weight);
        return;
    }
    const std::int64_t image = a >= 0 ? a / n : -((-a + n - 1) / n);
    add(static_cast<std::size_t>(a - image * n), image, weight);
}

/// Linear (cloud-in-cell) assignment of a unit point at y: weights 1 - f and f to the line nodes
/// floor(t) and floor(t) + 1, t = (y - ylo) / h_f, f = t - floor(t).
template <class Add> void depositPoint(const FineGrid& g, double y, const Add& add) {
    const double t = (y - g.ylo) / g.spacing(), s = std::floor(t), f = t - s;
    const auto a = static_cast<std::int64_t>(s);
    addToNode(g, a, 1.0 - f, add);
    addToNode(g, a + 1, f, add);
}

/// The same weights integrated over the uniform unit measure on the segment [y, y + r] (either
/// sign of r): each node interval [q, q + 1] it covers holds the length fraction l of it, about
/// the mean position q + m of that part, and the hat functions being linear there it gives
/// l (1 - m) to node q and l m to node q + 1, exactly; no cancellation for short segments (one
/// interval: the point weights at the midpoint).
template <class Add> void depositSegment(const FineGrid& g, double y, double r, const Add& add) {
    const double h = g.spacing();
    const double t0 = (std::min(y, y + r) - g.ylo) / h, t1 = (std::max(y, y + r) - g.ylo) / h;
    const double s0 = std::floor(t0), s1 = std::floor(t1);
    const auto first = static_cast<std::int64_t>(s0), last = static_cast<std::int64_t>(s1);
    if (first == last) {
        const double f = 0.5 * (t0 + t1) - s0;
        addToNode(g, first, 1.0 - f, add);
        addToNode(g, first + 1, f, add);
        return;
    }
    // The first interval [t0, first + 1], the whole ones between (l = 1 / (t1 - t0), m = 1/2:
    // each inner node gets l), the last [last, t1].
    const double inv = 1.0 / (t1 - t0);
    const double l0 = (s0 + 1.0 - t0) * inv, m0 = 0.5 * (t0 - s0 + 1.0);
    addToNode(g, first, l0 * (1.0 - m0), add);
    double carry = l0 * m0; // node q's share from interval q - 1
    for (std::int64_t q = first + 1; q < last; ++q) {
        addToNode(g, q, carry + 0.5 * inv, add);
        carry = 0.5 * inv;
    }
    const double l1 = (t1 - s1) * inv, m1 = 0.5 * (t1 - s1);
    addToNode(g, last, carry + l1 * (1.0 - m1), add);
    addToNode(g, last + 1, l1 * m1, add);
}

/// A node of the unwrapped line: its node in the box and the image it is seen through.
struct LineNode {
    std::size_t node;
    double image;
};
/// Line nodes lo .. hi.
std::vector<LineNode> lineNodes(const FineGrid& g, std::int64_t lo, std::int64_t hi);

/// The nodes' spreading, tabulated for a grid: cell[m - cell_first] = Phi(e_{k+1} - y_a) -
/// Phi(e_k - y_a) for node a = k per_cell + m, m = cell_first .. cell_first + cell.size() - 1
/// (every other m gives 0), and point[m + reach] = psi(m h_f), |m| <= reach.
struct KernelTables {
    std::int64_t cell_first = 0, reach = 0;
    std::vector<double> cell, point;

    KernelTables() = default;
    KernelTables(const GaussianKernel& kernel, const FineGrid& fine);
};

} // namespace dem::analysis
