#pragma once
// Pair sums of a per-particle field on a grid in the sheared frame of a Lees-Edwards cell, by FFT.
//
// The sheared frame. With the image offset o (the x shift of the cell above, centred into
// [-Lx/2, Lx/2) as LeesEdwardsBox::imageOffset), a particle at (x, y) of the primary cell has the
// sheared coordinates xi = (x - xlo) - o (y - ylo) / Ly (mod Lx), eta = y - ylo. In (xi, eta) the
// Lees-Edwards tiling is an ordinary torus: the image (x + o, y + Ly) has the same xi. A
// displacement (dxi, deta) of the sheared frame is the real displacement (dxi + o deta / Ly, deta),
// taken here to the minimum image as LeesEdwardsBox::separation does (deta folded into
// [-Ly/2, Ly/2) first, then dx into [-Lx/2, Lx/2)). Grid cells are hx by hy in the sheared frame,
// parallelograms of slope o / Ly in real space.
//
// The pair sums. Deposit f_i at the nearest grid point g_i (and a count 1 on a second grid); then
// S_ff(D) = sum over ordered pairs (i, j), i = j included, of f_i f_j [g_i - g_j = D (mod M)]
//         = IFFT(|FFT(f-grid)|^2)(D),
// and S_nn(D) likewise counts the pairs: O(M log M) per frame for M = Mx My grid points.
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

namespace dem::analysis {

/// The grid of a box of Lx by Ly: Mx points, the smallest number >= ceil(Lx / cell) with no prime
/// factor above 7 (FFTW's fast sizes), My likewise, spacing hx = Lx / Mx <= cell,
/// hy = Ly / My <= cell (lengths in d0). Grid point (a, b), 0 <= a < Mx,
/// 0 <= b < My, sits at xi = a hx, eta = b hy and is stored at index b Mx + a.
struct ShearedGrid {
    std::size_t mx = 0, my = 0;
    double lx = 0.0, ly = 0.0, hx = 0.0, hy = 0.0;

    /// Throws std::invalid_argument unless lx, ly and cell are positive and finite and the grid
    /// has at most 2^26 points.
    static ShearedGrid forBox(double lx, double ly, double cell);
    std::size_t points() const { return mx * my; }

    /// The offset as the sheared frame uses it: wrapped by Lx and centred into [-Lx/2, Lx/2).
    double centredOffset(double offset) const;
    /// The index of the grid point nearest to (x, y), a position of the primary cell
    /// [xlo, xlo + Lx) x [ylo, ylo + Ly), in the sheared frame of `offset` (nearest in xi and
    /// in eta, each modulo its period).
    std::size_t nearestPoint(double x, double y, double xlo, double ylo, double offset) const;

    struct Displacement {
        double dx, dy; ///< real, minimum image (y first)
    };
    /// The real displacement of the grid displacement (a, b) (indices modulo Mx, My) at `offset`:
    /// db = b folded into [-My/2, My/2), dy = db hy, dx = a hx + o dy / Ly folded into
    /// [-Lx/2, Lx/2), o the centred offset.
    Displacement displacement(std::size_t a, std::size_t b, double offset) const;
};

/// The autocorrelation of real grids by FFTW: a real-to-complex and a complex-to-real plan of one
/// grid size, made once with FFTW_ESTIMATE (so that the plan, and with it every bit of the result,
/// is the same in every run; FFTW_MEASURE may pick another algorithm each time) and used for every
/// frame. Not copyable; one instance per thread (FFTW's planner is not thread-safe, execution on
/// an instance's own arrays is).
class GridAutocorrelation {
public:
    explicit GridAutocorrelation(const ShearedGrid& grid);
    ~GridAutocorrelation();
    GridAutocorrelation(const GridAutocorrelation&) = delete;
    GridAutocorrelation& operator=(const GridAutocorrelation&) = delete;

    const ShearedGrid& grid() const { return grid_; }
    /// The grid the next add() transforms (grid().points() values, index b Mx + a), set to zero.
    std::span<double> clearedInput();
    /// Adds |FFT(input)|^2 to the spectrum of this autocorrelation (a vector field: call once per
    /// component, which gives sum_c f_c,i f_c,j). The input is left unspecified.
    void add();
    /// S(D) = sum_g v(g + D) v(g) of the grids added since the last result(), summed, at every
    /// grid displacement D (index b Mx + a); then starts afresh.
    std::vector<double> result();

private:
    struct Plans;
    ShearedGrid grid_;
    std::unique_ptr<Plans> plans_;
};

} // namespace dem::analysis
