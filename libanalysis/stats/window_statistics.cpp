#include "libanalysis/stats/window_statistics.hpp"

#include "libdem/core/observables.hpp"

namespace dem::analysis {

WindowStatistics windowStatistics(const RunFileReader& file, double from, double to) {
    WindowStatistics w;
    w.from = from;
    w.to = to;
    const std::vector<double> strain = file.observable(kStrainSeries);
    std::vector<std::size_t> rows;
    for (std::size_t k = 0; k < strain.size(); ++k)
        if (strain[k] >= from && strain[k] <= to) rows.push_back(k);
    w.samples = rows.size();
    if (!strain.empty()) {
        w.run_first = strain.front();
        w.run_last = strain.back();
    }
    if (!rows.empty()) {
        w.first = strain[rows.front()];
        w.last = strain[rows.back()];
    }
    for (const std::string& name : observableNames()) {
        if (name == kStrainSeries) continue;
        const std::vector<double> v = file.observable(name);
        std::vector<double> in_window;
        in_window.reserve(rows.size());
        for (std::size_t k : rows)
            if (k < v.size()) in_window.push_back(v[k]);
        w.observables.push_back({name, blockAverage(in_window)});
    }
    return w;
}

} // namespace dem::analysis
