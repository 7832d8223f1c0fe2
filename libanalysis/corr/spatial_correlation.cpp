#include "libanalysis/corr/spatial_correlation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// k folded into [-floor(m/2), ceil(m/2)) and shifted to a row or column of the map, whose first
/// entry is -floor(m/2).
std::size_t mapIndex(std::int64_t k, std::size_t m) {
    const auto mm = static_cast<std::int64_t>(m);
    k %= mm;
    if (k < 0) k += mm;
    if (2 * k >= mm) k -= mm;
    return static_cast<std::size_t>(k + mm / 2);
}

} // namespace

const std::vector<std::string>& correlationFieldNames() {
    static const std::vector<std::string> names = {"spin", "torque", "pressure",
                                                   "nonaffine-velocity"};
    return names;
}

std::optional<CorrelationField> correlationFieldNamed(const std::string& name) {
    const auto& names = correlationFieldNames();
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) return std::nullopt;
    return static_cast<CorrelationField>(it - names.begin());
}

const std::string& nameOf(CorrelationField field) {
    return correlationFieldNames()[static_cast<std::size_t>(field)];
}

std::vector<std::vector<double>> fieldValues(const Frame& frame, CorrelationField field) {
    const Particles& p = frame.particles;
    const std::size_t n = p.size();
    switch (field) {
    case CorrelationField::Spin:
        return {p.omega};
    case CorrelationField::Torque:
        return {p.torque};
    case CorrelationField::Pressure:
        if (frame.pressure.size() != n)
            throw std::invalid_argument("frame at step " + std::to_string(frame.step) + " holds " +
                                        std::to_string(frame.pressure.size()) +
                                        " particle pressures for " + std::to_string(n) +
                                        " particles");
        return {frame.pressure};
    case CorrelationField::NonaffineVelocity: {
        // The affine profile of the drive: the image above moves with +shear_velocity, and the
        // profile is centred on the cell (zero mean).
        const double rate = frame.shear_velocity / frame.ly;
        const double y_mid = frame.ylo + 0.5 * frame.ly;
        std::vector<double> dvx(n);
        for (std::size_t i = 0; i < n; ++i)
            dvx[i] = p.vx[i] - rate * (p.y[i] - y_mid);
        return {dvx, p.vy};
    }
    }
    throw std::logic_error("unknown correlation field");
}

GridPairSums gridPairSums(const Frame& frame, const std::vector<std::vector<double>>& values,
                          GridAutocorrelation& fft) {
    const ShearedGrid& g = fft.grid();
    const Particles& p = frame.particles;
    const std::size_t n = p.size();
    std::vector<std::size_t> cell(n);
    for (std::size_t i = 0; i < n; ++i)
        cell[i] = g.nearestPoint(p.x[i], p.y[i], frame.xlo, frame.ylo, frame.offset);
    GridPairSums s;
    for (const std::vector<double>& v : values) {
        std::span<double> grid = fft.clearedInput();
        for (std::size_t i = 0; i < n; ++i)
            grid[cell[i]] += v[i];
        fft.add();
    }
    s.ff = fft.result();
    std::span<double> grid = fft.clearedInput();
    for (std::size_t i = 0; i < n; ++i)
        grid[cell[i]] += 1.0;
    fft.add();
    s.nn = fft.result();
    for (std::size_t k = 0; k < s.nn.size(); ++k) {
        s.nn[k] = std::round(s.nn[k]);
        if (s.nn[k] == 0.0) s.ff[k] = 0.0;
    }
    return s;
}

SpatialCorrelation::SpatialCorrelation(const CorrelationOptions& options) : options_(options) {
    if (!(options_.cell > 0.0 && std::isfinite(options_.cell)))
        throw std::invalid_argument("cell = " + std::to_string(options_.cell) +
                                    ": must be positive");
    dr_ = options_.dr > 0.0 ? options_.dr : options_.cell;
    if (!std::isfinite(dr_))
        throw std::invalid_argument("dr = " + std::to_string(dr_) + ": must be positive");
}

SpatialCorrelation::~SpatialCorrelation() = default;

void SpatialCorrelation::prepare(const FrameWindow&) {
    frames_ = particles_ = shell_frames_ = 0;
    fft_.reset();
    shell_sums_ = ShellSums(options_.shells);
    shell_frame_sum_.assign(options_.shells + 1, 0.0);
    shell_frame_count_.assign(options_.shells + 1, 0.0);
}

void SpatialCorrelation::frame(const Frame& f, double) {
    const std::string at = "frame at step " + std::to_string(f.step);
    if (!fft_) {
        // The grid, its plans and the accumulators: once, from the first frame's box (constant
        // during a run).
        grid_ = ShearedGrid::forBox(f.lx, f.ly, options_.cell);
        fft_ = std::make_unique<GridAutocorrelation>(grid_);
        xlo_ = f.xlo;
        ylo_ = f.ylo;
        const double rmax = 0.5 * std::min(f.lx, f.ly);
        const auto bins = static_cast<std::size_t>(std::max(1.0, std::floor(rmax / dr_)));
        pair_sum_.assign(bins, 0.0);
        pair_count_.assign(bins, 0.0);
        if (options_.map) {
            map_sum_.assign(grid_.points(), 0.0);
            map_count_.assign(grid_.points(), 0.0);
        }
        square_sum_ = values_ = 0.0;
    } else if (f.lx != grid_.lx || f.ly != grid_.ly || f.xlo != xlo_ || f.ylo != ylo_) {
        throw std::invalid_argument(at + ": the box differs from the first frame's");
    }
    const Particles& p = f.particles;
    const std::size_t n = p.size();
    for (std::size_t i = 0; i < n; ++i)
        if (!(p.y[i] >= f.ylo && p.y[i] <= f.ylo + f.ly && p.x[i] >= f.xlo &&
              p.x[i] <= f.xlo + f.lx))
            throw std::invalid_argument(at + ": particle id " + std::to_string(p.id[i]) +
                                        " lies outside the primary cell");

    std::vector<std::vector<double>> values = fieldValues(f, options_.field);
    double self = 0.0;
    for (std::vector<double>& v : values) {
        if (!options_.keep_mean && n > 0) {
            double mean = 0.0;
            for (const double x : v)
                mean += x;
            mean /= static_cast<double>(n);
            for (double& x : v)
                x -= mean;
        }
        for (const double x : v)
            self += x * x;
    }
    GridPairSums s = gridPairSums(f, values, *fft_);
    // Pairs i != j only: the self terms sit at D = 0.
    s.ff[0] -= self;
    s.nn[0] -= static_cast<double>(n);
    if (s.nn[0] == 0.0) s.ff[0] = 0.0;
    square_sum_ += self;
    values_ += static_cast<double>(n);

    const double rmax = static_cast<double>(pair_sum_.size()) * dr_;
    const double o = grid_.centredOffset(f.offset);
    for (std::size_t b = 0; b < grid_.my; ++b) {
        const ShearedGrid::Displacement row = grid_.displacement(0, b, f.offset);
        // The row's real x shift in whole cells (the map's columns): o dy / Ly, rounded.
        const auto shift =
            static_cast<std::int64_t>(std::floor(o * (row.dy / grid_.ly) / grid_.hx + 0.5));
        for (std::size_t a = 0; a < grid_.mx; ++a) {
            const std::size_t k = b * grid_.mx + a;
            if (s.nn[k] == 0.0) continue;
            const ShearedGrid::Displacement d = grid_.displacement(a, b, f.offset);
            const double r = std::sqrt(d.dx * d.dx + d.dy * d.dy);
            if (r < rmax) {
                auto bin = static_cast<std::size_t>(r / dr_);
                if (bin >= pair_sum_.size()) bin = pair_sum_.size() - 1;
                pair_sum_[bin] += s.ff[k];
                pair_count_[bin] += s.nn[k];
            }
            if (options_.map) {
                const std::size_t m = mapIndex(static_cast<std::int64_t>(b), grid_.my) * grid_.mx +
                                      mapIndex(static_cast<std::int64_t>(a) + shift, grid_.mx);
                map_sum_[m] += s.ff[k];
                map_count_[m] += s.nn[k];
            }
        }
    }

    if (options_.shells > 0 && (f.pairs || options_.require_pairs)) {
        const ShellSums mine = torqueSignShells(f, options_.shells, options_.attractive_shell);
        shell_sums_.add(mine);
        for (std::size_t k = 1; k <= options_.shells; ++k)
            if (mine.pairs[k] > 0) {
                shell_frame_sum_[k] += mine.correlation(k);
                shell_frame_count_[k] += 1.0;
            }
        ++shell_frames_;
    }
    ++frames_;
    particles_ = n;
}

std::vector<double> SpatialCorrelation::binCentres() const {
    std::vector<double> r(pair_sum_.size());
    for (std::size_t k = 0; k < r.size(); ++k)
        r[k] = (static_cast<double>(k) + 0.5) * dr_;
    return r;
}

double SpatialCorrelation::meanSquare() const {
    return values_ > 0.0 ? square_sum_ / values_ : kNaN;
}

std::vector<double> SpatialCorrelation::correlation() const {
    const double m2 = meanSquare();
    std::vector<double> c(pair_sum_.size(), kNaN);
    if (!(m2 > 0.0)) return c;
    for (std::size_t k = 0; k < c.size(); ++k)
        if (pair_count_[k] > 0.0) c[k] = pair_sum_[k] / pair_count_[k] / m2;
    return c;
}

double SpatialCorrelation::correlationLength() const {
    const double level = std::exp(-1.0);
    const std::vector<double> c = correlation();
    const std::vector<double> r = binCentres();
    double r_prev = 0.0, c_prev = 1.0;
    for (std::size_t k = 0; k < c.size(); ++k) {
        if (std::isnan(c[k])) continue;
        if (c[k] < level) return r_prev + (c_prev - level) / (c_prev - c[k]) * (r[k] - r_prev);
        r_prev = r[k];
        c_prev = c[k];
    }
    return kNaN;
}

std::vector<double> SpatialCorrelation::mapCorrelation() const {
    const double m2 = meanSquare();
    std::vector<double> c(map_sum_.size(), kNaN);
    if (!(m2 > 0.0)) return c;
    for (std::size_t k = 0; k < c.size(); ++k)
        if (map_count_[k] > 0.0) c[k] = map_sum_[k] / map_count_[k] / m2;
    return c;
}

std::vector<double> SpatialCorrelation::shellFrameMean() const {
    std::vector<double> m(shell_frame_sum_.size(), kNaN);
    for (std::size_t k = 1; k < m.size(); ++k)
        if (shell_frame_count_[k] > 0.0) m[k] = shell_frame_sum_[k] / shell_frame_count_[k];
    return m;
}

} // namespace dem::analysis
