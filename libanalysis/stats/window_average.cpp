#include "libanalysis/stats/window_average.hpp"

#include "libdem/core/observables.hpp"

#include <cmath>
#include <limits>

namespace dem::analysis {

std::vector<WindowAverage> windowAverages(const RunFileReader& file, double from, double to) {
    const std::vector<double> strain = file.observable("strain");
    std::vector<WindowAverage> out;
    for (const std::string& name : observableNames()) {
        if (name == "strain") continue;
        const std::vector<double> v = file.observable(name);
        WindowAverage a{name, 0.0, 0};
        for (std::size_t k = 0; k < v.size() && k < strain.size(); ++k) {
            if (strain[k] < from || strain[k] > to || !std::isfinite(v[k])) continue;
            a.mean += v[k];
            ++a.samples;
        }
        a.mean = a.samples ? a.mean / static_cast<double>(a.samples)
                           : std::numeric_limits<double>::quiet_NaN();
        out.push_back(a);
    }
    return out;
}

} // namespace dem::analysis
