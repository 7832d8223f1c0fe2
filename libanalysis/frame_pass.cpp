#include "libanalysis/frame_pass.hpp"

#include "libdem/core/observables.hpp"

#include <map>

namespace dem::analysis {

FrameWindow frameWindow(const RunFileReader& file, double from, double to) {
    FrameWindow w;
    w.from = from;
    w.to = to;
    const std::vector<std::int64_t> steps = file.observableSteps(kStrainSeries);
    const std::vector<double> strain = file.observable(kStrainSeries);
    std::map<std::int64_t, double> strain_of;
    for (std::size_t k = 0; k < steps.size() && k < strain.size(); ++k)
        strain_of[steps[k]] = strain[k];
    const std::vector<std::int64_t>& frames = file.frameSteps();
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const auto it = strain_of.find(frames[k]);
        if (it == strain_of.end() || it->second < from || it->second > to) continue;
        w.frames.push_back(k);
        w.strain.push_back(it->second);
    }
    if (file.checkpointCount() > 0)
        w.shear_rate = file.checkpoint(file.checkpointCount() - 1).box.shearRate();
    return w;
}

void runPass(const RunFileReader& file, const FrameWindow& window, FramePass& pass) {
    pass.prepare(window);
    for (std::size_t k = 0; k < window.frames.size(); ++k)
        pass.frame(file.frame(window.frames[k]), window.strain[k]);
    pass.conclude();
}

} // namespace dem::analysis
