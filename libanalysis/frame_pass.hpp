#pragma once
// An analysis pass over the frames of a strain window, as MDAnalysis's AnalysisBase or a freud
// compute object: prepare, one frame at a time, conclude. Frames are read one at a time, so a
// pass holds one frame and its own accumulators, whatever the length of the trajectory.
#include "libdem/format/run_file_reader.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dem::analysis {

/// The frames of a run whose strain lies in [from, to] (a frame's strain is that of the sample
/// of its step: every frame step is a sample step).
struct FrameWindow {
    double from = 0.0, to = 0.0;
    std::vector<std::size_t> frames;          ///< indices into the file's frames, in time order
    std::vector<double> strain;               ///< of each
    double shear_rate = 0.0;                  ///< in force at the run's end
    std::size_t file_frames = 0;              ///< frames the file holds
    double file_first = 0.0, file_last = 0.0; ///< strain of its first and last frame
};
FrameWindow frameWindow(const RunFileReader& file, double from, double to);

class FramePass {
public:
    virtual ~FramePass() = default;
    virtual void prepare(const FrameWindow& window) = 0;
    /// `frame` lives until the call returns (runPass reads every frame into one storage): a pass
    /// keeps what it needs, not a reference.
    virtual void frame(const Frame& frame, double strain) = 0;
    virtual void conclude() = 0;
};

/// Several passes over the same frames, each frame read once and handed to each in turn.
class PassGroup : public FramePass {
public:
    explicit PassGroup(std::vector<FramePass*> passes) : passes_(std::move(passes)) {}
    void prepare(const FrameWindow& window) override {
        for (FramePass* p : passes_)
            p->prepare(window);
    }
    void frame(const Frame& frame, double strain) override {
        for (FramePass* p : passes_)
            p->frame(frame, strain);
    }
    void conclude() override {
        for (FramePass* p : passes_)
            p->conclude();
    }

private:
    std::vector<FramePass*> passes_;
};

/// The storage index of particle `id` in `frame` (particles in ascending id order); throws
/// std::invalid_argument naming the id and the frame's step when the frame does not hold it.
std::size_t indexOfId(const Frame& frame, std::int64_t id);

/// Throws std::runtime_error naming the file (`path`), the window and the strain range of the
/// file's frames when `window` holds no frame.
void requireFrames(const FrameWindow& window, const std::string& path);

/// Runs `pass` over the frames of `window`.
void runPass(const RunFileReader& file, const FrameWindow& window, FramePass& pass);

} // namespace dem::analysis
