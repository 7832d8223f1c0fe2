#include "libanalysis/dist/contact_distributions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem::analysis {

void ContactDistributions::prepare(const FrameWindow& window) {
    coulomb_fraction_.reserve(window.frames.size());
    contacts_.reserve(window.frames.size());
    shell_.reserve(window.frames.size());
}

void ContactDistributions::frame(const Frame& f, double) {
    if (!f.pairs)
        throw std::invalid_argument("frame at step " + std::to_string(f.step) +
                                    " has no pairs (a file before schema 1.5)");
    const Particles& p = f.particles;
    auto speciesOf = [&](std::int64_t id) { return p.type[indexOfId(f, id)]; };
    double sum_fn = 0.0;
    std::size_t contacts = 0, shell = 0;
    for (const FramePair& e : *f.pairs) {
        if (e.normal_conservative > 0.0) {
            sum_fn += e.normal_conservative + e.normal_dissipative;
            ++contacts;
        } else {
            ++shell;
        }
    }
    contacts_.push_back(static_cast<double>(contacts));
    shell_.push_back(static_cast<double>(shell));
    const double mean_fn = contacts > 0 ? sum_fn / static_cast<double>(contacts) : 0.0;
    std::size_t at_limit = 0;
    for (const FramePair& e : *f.pairs) {
        if (!(e.normal_conservative > 0.0)) continue;
        const double fn = e.normal_conservative + e.normal_dissipative;
        const double ft = std::hypot(e.tangential_x, e.tangential_y);
        if (mean_fn > 0.0) {
            normal_.add(fn / mean_fn);
            tangential_.add(ft / mean_fn);
            const int types = speciesOf(e.id_i) + speciesOf(e.id_j); // 2, 3 or 4
            normal_by_type_[static_cast<std::size_t>(std::clamp(types - 2, 0, 2))].add(fn /
                                                                                       mean_fn);
        }
        if (mu_ > 0.0) {
            const double cap = mu_ * std::fabs(fn);
            if (cap > 0.0) mobilisation_.add(ft / cap);
            at_limit += ft >= (1.0 - kCoulombTolerance) * cap;
        }
    }
    coulomb_fraction_.push_back(contacts > 0 && mu_ > 0.0
                                    ? static_cast<double>(at_limit) / static_cast<double>(contacts)
                                    : std::numeric_limits<double>::quiet_NaN());
}

} // namespace dem::analysis
