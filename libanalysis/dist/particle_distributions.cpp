#include "libanalysis/dist/particle_distributions.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem::analysis {

void Histogram::add(double v) {
    total += 1.0;
    if (v < lo) {
        below += 1.0;
    } else if (v >= hi) {
        above += 1.0;
    } else {
        auto b = static_cast<std::size_t>((v - lo) / width());
        if (b >= counts.size()) b = counts.size() - 1; // rounding at the top edge
        counts[b] += 1.0;
    }
}

std::vector<double> Histogram::density() const {
    std::vector<double> d(counts.size(), 0.0);
    if (total > 0.0)
        for (std::size_t b = 0; b < counts.size(); ++b)
            d[b] = counts[b] / (total * width());
    return d;
}

std::vector<double> Histogram::cumulative() const {
    std::vector<double> c(counts.size(), 0.0);
    double run = below;
    for (std::size_t b = 0; b < counts.size(); ++b) {
        run += counts[b];
        c[b] = total > 0.0 ? run / total : 0.0;
    }
    return c;
}

double Histogram::quantile(double q) const {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (total <= 0.0) return nan;
    double target = q * total, run = below;
    if (target < run) return nan;
    for (std::size_t b = 0; b < counts.size(); ++b) {
        if (run + counts[b] >= target && counts[b] > 0.0)
            return lo + (static_cast<double>(b) + (target - run) / counts[b]) * width();
        run += counts[b];
    }
    return nan;
}

void ParticleDistributions::prepare(const FrameWindow& window) {
    if (!(window.shear_rate != 0.0))
        throw std::invalid_argument("the spin distribution needs a sheared run (rate 0)");
    half_rate_ = 0.5 * std::fabs(window.shear_rate);
}

void ParticleDistributions::frame(const Frame& f, double) {
    const Particles& p = f.particles;
    const std::size_t n = p.size();
    double p2 = 0.0, t2 = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        p2 += f.pressure[i] * f.pressure[i];
        t2 += p.torque[i] * p.torque[i];
    }
    const double p_rms = std::sqrt(p2 / static_cast<double>(n));
    const double t_rms = std::sqrt(t2 / static_cast<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
        const bool known = p.type[i] == 1 || p.type[i] == 2;
        OfSpecies& mine = by_species_[slot(p.type[i])];
        if (p_rms > 0.0) {
            pressure_.add(f.pressure[i] / p_rms);
            if (known) mine.p.add(f.pressure[i] / p_rms);
        }
        if (t_rms > 0.0) {
            torque_.add(p.torque[i] / t_rms);
            if (known) mine.t.add(p.torque[i] / t_rms);
        }
        spin_.add(std::fabs(p.omega[i]) / half_rate_);
        if (known) mine.w.add(std::fabs(p.omega[i]) / half_rate_);
    }
    ++frames_;
    particles_ = n;
}

} // namespace dem::analysis
