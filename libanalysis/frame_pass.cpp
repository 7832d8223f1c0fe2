#include "libanalysis/frame_pass.hpp"

#include "libdem/core/observables.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>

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
    w.file_frames = frames.size();
    for (std::size_t k = 0; k < frames.size(); ++k) {
        const auto it = strain_of.find(frames[k]);
        if (it != strain_of.end()) {
            if (k == 0) w.file_first = it->second;
            w.file_last = it->second;
        }
        if (it == strain_of.end() || it->second < from || it->second > to) continue;
        w.frames.push_back(k);
        w.strain.push_back(it->second);
    }
    if (file.checkpointCount() > 0)
        w.shear_rate = file.checkpoint(file.checkpointCount() - 1).box.shearRate();
    return w;
}

std::size_t indexOfId(const Frame& frame, std::int64_t id) {
    const std::vector<std::int64_t>& ids = frame.particles.id;
    // Ids are strictly ascending (the reader checks it): when they are contiguous, as dem-sim
    // writes them, the index is the offset from the first; otherwise a binary search.
    if (!ids.empty() && ids.back() - ids.front() == static_cast<std::int64_t>(ids.size()) - 1 &&
        id >= ids.front() && id <= ids.back())
        return static_cast<std::size_t>(id - ids.front());
    const auto it = std::lower_bound(ids.begin(), ids.end(), id);
    if (it == ids.end() || *it != id)
        throw std::invalid_argument("a pair names particle id " + std::to_string(id) +
                                    ", which frame at step " + std::to_string(frame.step) +
                                    " does not hold");
    return static_cast<std::size_t>(it - ids.begin());
}

void requireFrames(const FrameWindow& w, const std::string& path) {
    if (!w.frames.empty()) return;
    char m[320];
    std::snprintf(m, sizeof m,
                  ": no frame in the window %g <= strain <= %g (its %zu frames span strain %g to "
                  "%g; set frame-strain or frame-interval so that the window holds some)",
                  w.from, w.to, w.file_frames, w.file_first, w.file_last);
    throw std::runtime_error(path + m);
}

void runPass(const RunFileReader& file, const FrameWindow& window, FramePass& pass) {
    pass.prepare(window);
    Frame frame; // one storage for every frame: a pass may not keep a reference past frame()
    for (std::size_t k = 0; k < window.frames.size(); ++k) {
        file.readFrame(window.frames[k], frame);
        pass.frame(frame, window.strain[k]);
    }
    pass.conclude();
}

} // namespace dem::analysis
