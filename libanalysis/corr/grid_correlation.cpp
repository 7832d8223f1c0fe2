#include "libanalysis/corr/grid_correlation.hpp"

#include <fftw3.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace dem::analysis {
namespace {

std::size_t wrapIndex(double nearest, std::size_t m) {
    const auto mm = static_cast<std::int64_t>(m);
    std::int64_t k = static_cast<std::int64_t>(nearest) % mm;
    if (k < 0) k += mm;
    return static_cast<std::size_t>(k);
}

/// The smallest n' >= n whose prime factors are 2, 3, 5 and 7 alone: sizes FFTW transforms with its
/// fastest codelets (a size with a large prime factor, as 219 = 3 x 73, costs several times more).
double fastSize(double n) {
    for (auto m = static_cast<std::uint64_t>(n);; ++m) {
        std::uint64_t r = m;
        for (const std::uint64_t p : {2u, 3u, 5u, 7u})
            while (r % p == 0)
                r /= p;
        if (r == 1) return static_cast<double>(m);
    }
}

} // namespace

ShearedGrid ShearedGrid::forBox(double lx, double ly, double cell) {
    if (!(lx > 0.0 && ly > 0.0 && std::isfinite(lx) && std::isfinite(ly)))
        throw std::invalid_argument("the box must have positive finite sides");
    if (!(cell > 0.0 && std::isfinite(cell)))
        throw std::invalid_argument("cell = " + std::to_string(cell) + ": must be positive");
    const double cx = std::ceil(lx / cell), cy = std::ceil(ly / cell);
    if (!(cx * cy <= static_cast<double>(std::size_t{1} << 26)))
        throw std::invalid_argument("cell = " + std::to_string(cell) + ": gives a grid of " +
                                    std::to_string(cx) + " x " + std::to_string(cy) +
                                    " points, more than 2^26");
    const double nx = fastSize(cx), ny = fastSize(cy);
    ShearedGrid g;
    g.mx = static_cast<std::size_t>(nx);
    g.my = static_cast<std::size_t>(ny);
    g.lx = lx;
    g.ly = ly;
    g.hx = lx / nx;
    g.hy = ly / ny;
    return g;
}

double ShearedGrid::centredOffset(double offset) const {
    double w = std::fmod(offset, lx);
    if (w < 0.0) w += lx;
    return w >= 0.5 * lx ? w - lx : w;
}

std::size_t ShearedGrid::nearestPoint(double x, double y, double xlo, double ylo,
                                      double offset) const {
    const double eta = y - ylo;
    const double xi = (x - xlo) - centredOffset(offset) * (eta / ly);
    const std::size_t a = wrapIndex(std::floor(xi / hx + 0.5), mx);
    const std::size_t b = wrapIndex(std::floor(eta / hy + 0.5), my);
    return b * mx + a;
}

ShearedGrid::Displacement ShearedGrid::displacement(std::size_t a, std::size_t b,
                                                    double offset) const {
    auto db = static_cast<std::int64_t>(b % my);
    if (2 * db >= static_cast<std::int64_t>(my)) db -= static_cast<std::int64_t>(my);
    const double dy = static_cast<double>(db) * hy;
    double dx = static_cast<double>(a % mx) * hx + centredOffset(offset) * (dy / ly);
    dx -= lx * std::floor(dx / lx + 0.5);
    return {dx, dy};
}

/// FFTW's arrays (fftw_malloc: aligned for its SIMD codelets) and the two plans on them.
struct GridAutocorrelation::Plans {
    std::size_t real_size = 0, complex_size = 0;
    double* in = nullptr;             ///< real input grid, My x Mx
    fftw_complex* spectrum = nullptr; ///< FFT of `in`, then the c2r input, My x (Mx/2 + 1)
    double* power = nullptr;          ///< the accumulated |F|^2, My x (Mx/2 + 1)
    double* out = nullptr;            ///< the c2r output, My x Mx
    fftw_plan forward = nullptr, backward = nullptr;

    explicit Plans(const ShearedGrid& g) {
        real_size = g.points();
        complex_size = g.my * (g.mx / 2 + 1);
        in = fftw_alloc_real(real_size);
        out = fftw_alloc_real(real_size);
        power = fftw_alloc_real(complex_size);
        spectrum = fftw_alloc_complex(complex_size);
        if (in && out && power && spectrum) {
            const int ny = static_cast<int>(g.my), nx = static_cast<int>(g.mx);
            forward = fftw_plan_dft_r2c_2d(ny, nx, in, spectrum, FFTW_ESTIMATE);
            backward = fftw_plan_dft_c2r_2d(ny, nx, spectrum, out, FFTW_ESTIMATE);
        }
        if (!forward || !backward) {
            release();
            throw std::runtime_error("FFTW could not allocate or plan a " + std::to_string(g.mx) +
                                     " x " + std::to_string(g.my) + " grid");
        }
        for (std::size_t k = 0; k < complex_size; ++k)
            power[k] = 0.0;
    }
    ~Plans() { release(); }
    Plans(const Plans&) = delete;
    Plans& operator=(const Plans&) = delete;

    void release() {
        if (forward) fftw_destroy_plan(forward);
        if (backward) fftw_destroy_plan(backward);
        fftw_free(in);
        fftw_free(out);
        fftw_free(power);
        fftw_free(spectrum);
        forward = backward = nullptr;
        in = out = power = nullptr;
        spectrum = nullptr;
    }
};

GridAutocorrelation::GridAutocorrelation(const ShearedGrid& grid)
    : grid_(grid), plans_(std::make_unique<Plans>(grid)) {}

GridAutocorrelation::~GridAutocorrelation() = default;

std::span<double> GridAutocorrelation::clearedInput() {
    for (std::size_t k = 0; k < plans_->real_size; ++k)
        plans_->in[k] = 0.0;
    return {plans_->in, plans_->real_size};
}

void GridAutocorrelation::add() {
    fftw_execute(plans_->forward);
    for (std::size_t k = 0; k < plans_->complex_size; ++k) {
        const double re = plans_->spectrum[k][0], im = plans_->spectrum[k][1];
        plans_->power[k] += re * re + im * im;
    }
}

std::vector<double> GridAutocorrelation::result() {
    // Wiener-Khinchin on the torus: sum_g v(g + D) v(g) = (1/M) sum_k |V(k)|^2 e^{2 pi i k.D/M};
    // FFTW's backward transform leaves out the 1/M.
    for (std::size_t k = 0; k < plans_->complex_size; ++k) {
        plans_->spectrum[k][0] = plans_->power[k];
        plans_->spectrum[k][1] = 0.0;
        plans_->power[k] = 0.0;
    }
    fftw_execute(plans_->backward);
    const double scale = 1.0 / static_cast<double>(plans_->real_size);
    std::vector<double> s(plans_->real_size);
    for (std::size_t k = 0; k < plans_->real_size; ++k)
        s[k] = plans_->out[k] * scale;
    return s;
}

} // namespace dem::analysis
