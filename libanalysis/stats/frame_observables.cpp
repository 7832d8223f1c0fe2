#include "libanalysis/stats/frame_observables.hpp"

#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace dem::analysis {
namespace {

int sign(double v) {
    return (v > 0.0) - (v < 0.0);
}

} // namespace

Observables frameObservables(const Frame& frame, double strain, int profile_bins) {
    if (!frame.pairs)
        throw std::invalid_argument("frame at step " + std::to_string(frame.step) +
                                    " has no pairs (a file before schema 1.5)");
    const Particles& p = frame.particles;
    const std::size_t n = p.size();
    const double rate = frame.shear_velocity / frame.ly;
    LeesEdwardsBox box(frame.lx, frame.ly, rate, 1.0);
    box.setOrigin(frame.xlo, frame.ylo);
    box.setReference(0, frame.offset, 0.0); // the frame's offset, as the engine had it
    auto indexOf = [&frame](std::int64_t id) { return indexOfId(frame, id); };

    Observables o;
    o.strain = strain;
    // The pair virial W = sum over pairs r_ij (x) F_ij, each pair once.
    std::size_t contacts = 0;
    long long sign_sum = 0;
    auto add = [&o](VirialPart part, double dx, double dy, double fx, double fy) {
        StressTensor& s = o.part[static_cast<int>(part)];
        s.xx += dx * fx;
        s.yy += dy * fy;
        s.xy += dx * fy;
        s.yx += dy * fx;
    };
    for (const FramePair& e : *frame.pairs) {
        const std::size_t i = indexOf(e.id_i), j = indexOf(e.id_j);
        const Separation s = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
        const double r = std::hypot(s.dx, s.dy);
        const double nx = s.dx / r, ny = s.dy / r;
        const bool contact = e.normal_conservative > 0.0;
        add(contact ? VirialPart::Repulsive : VirialPart::Attractive, s.dx, s.dy,
            e.normal_conservative * nx, e.normal_conservative * ny);
        add(VirialPart::Dissipative, s.dx, s.dy, e.normal_dissipative * nx,
            e.normal_dissipative * ny);
        add(VirialPart::Tangential, s.dx, s.dy, e.tangential_x, e.tangential_y);
        if (!contact) continue;
        ++contacts;
        sign_sum += sign(p.torque[i]) * sign(p.torque[j]);
        o.max_overlap = std::max(o.max_overlap, p.radius[i] + p.radius[j] - r);
    }
    const double inv_area = 1.0 / box.area();
    for (StressTensor& s : o.part) {
        s.xx *= -inv_area;
        s.yy *= -inv_area;
        s.xy *= -inv_area;
        s.yx *= -inv_area;
    }

    // The kinetic stress about V_x(y) and the sums over particles, as the engine computes them.
    const int bins = profile_bins > 0 ? profile_bins : defaultProfileBins(frame.ly);
    completeSample(o, particleSums(p, frame.ylo, frame.ly, box.area(), bins), n,
                   2.0 * static_cast<double>(contacts), rate);
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    o.torque_sign_correlation =
        contacts > 0 ? static_cast<double>(sign_sum) / static_cast<double>(contacts) : nan;
    return o;
}

void FrameObservableSeries::prepare(const FrameWindow& window) {
    values_.assign(observableNames().size(), {});
    for (auto& v : values_)
        v.reserve(window.frames.size());
}

void FrameObservableSeries::frame(const Frame& frame, double strain) {
    const std::vector<double> v = flatten(frameObservables(frame, strain, profile_bins_));
    for (std::size_t k = 0; k < v.size(); ++k)
        values_[k].push_back(v[k]);
}

WindowStatistics frameWindowStatistics(const RunFileReader& file, double from, double to,
                                       int profile_bins) {
    const FrameWindow window = frameWindow(file, from, to);
    WindowStatistics w;
    w.from = from;
    w.to = to;
    w.samples = window.frames.size();
    const std::vector<double> strain = file.observable(kStrainSeries);
    if (!strain.empty()) {
        w.run_first = strain.front();
        w.run_last = strain.back();
    }
    if (window.frames.empty()) return w;
    w.first = window.strain.front();
    w.last = window.strain.back();
    FrameObservableSeries series(profile_bins);
    runPass(file, window, series);
    const std::vector<std::string>& names = observableNames();
    for (std::size_t k = 0; k < names.size(); ++k)
        if (names[k] != kStrainSeries)
            w.observables.push_back({names[k], blockAverage(series.values()[k])});
    return w;
}

} // namespace dem::analysis
