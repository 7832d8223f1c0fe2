#pragma once
// Coarse graining across the gradient direction y, after MercuryCG (Weinhart, Thornton, Luding &
// Bokhove, Granular Matter 14, 289 (2012); Weinhart et al., Powder Technol. 293, 138 (2016)):
// a particle's quantity is spread by a kernel psi(y - y_i), and a pair's contact stress along its
// branch vector, psi integrated over the segment from r_i to r_j. Fields are averaged along x,
// so the kernel is 1D in y (the 2D kernel integrated over x) and a field is a density per unit
// area: a particle contributes q psi(y - y_i) / lx.
//
// The profile is reported as cell averages on a periodic grid of n cells of width h = ly / n:
// the value of cell k is (1/h) times the integral of the kernel field over [ylo + k h,
// ylo + (k+1) h). The cell sums are then exact: sum_k h lx rho_k is the total mass and the mean
// of sigma_xy over the cells is the box's virial stress, to round-off, for any width and grid.
#include <cmath>
#include <cstddef>
#include <cstdint>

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
    /// Psi(u) = integral of Phi from -inf to u: 0 for u <= -c, exactly u for u >= c (psi is even).
    double cumulativeIntegral(double u) const;
    /// The y-antiderivative of the branch-line weight: L(u, r) = int_0^1 Phi(u + s r) ds, so that
    /// int_0^1 psi(y - y_i + s r_y) ds = dL/dy at u = y - y_i. Exactly 0 when u + s r <= -c and
    /// exactly 1 when u + s r >= c for every s in [0, 1].
    double lineCumulative(double u, double r) const;

private:
    double w_, c_, s_; ///< width, cutoff, sqrt(2) w
    double norm_;      ///< erf(c / s): the mass of the untruncated Gaussian inside the cutoff
    double tail_;      ///< A(-c) of cumulativeIntegral
};

/// The cells [ylo + k h, ylo + (k+1) h), k = 0 .. n-1, h = ly / n, of a profile across y, and
/// the unwrapped line beyond them: cell k of the line is cell k mod n of the box, seen through
/// the periodic image floor(k / n) (image +1 lies a period above the box).
struct ProfileGrid {
    double ylo = 0.0, ly = 1.0;
    std::size_t cells = 1;

    double spacing() const { return ly / static_cast<double>(cells); }
    double edge(std::int64_t k) const { return ylo + static_cast<double>(k) * spacing(); }
    double centre(std::size_t k) const { return ylo + (static_cast<double>(k) + 0.5) * spacing(); }
};

/// Spreads a unit quantity over the cells by `cumulative` (a function of y that is exactly 0 at
/// and below `lo` and exactly 1 at and above `hi`): calls add(cell, image, fraction) with fraction
/// = cumulative(e_{k+1}) - cumulative(e_k) for each line cell k that [lo, hi] touches, cell =
/// k mod n and image = floor(k / n). The fractions telescope, so they sum to 1 to round-off.
template <class Cumulative, class Add>
void spreadOverCells(const ProfileGrid& grid, double lo, double hi, const Cumulative& cumulative,
                     const Add& add) {
    const double h = grid.spacing();
    const auto first = static_cast<std::int64_t>(std::floor((lo - grid.ylo) / h));
    const auto last = static_cast<std::int64_t>(std::ceil((hi - grid.ylo) / h)); // an edge
    const auto n = static_cast<std::int64_t>(grid.cells);
    double below = 0.0; // cumulative(e_first) is 0: e_first <= lo
    for (std::int64_t k = first; k < last; ++k) {
        const double above = k + 1 == last ? 1.0 : cumulative(grid.edge(k + 1));
        const std::int64_t image = k >= 0 ? k / n : -((-k + n - 1) / n);
        add(static_cast<std::size_t>(k - image * n), image, above - below);
        below = above;
    }
}

} // namespace dem::analysis
