#pragma once
// Reads a run file of any minor version of schema kSchemaMajor (schemas/run-file.md). Everything
// it returns is validated: a foreign, truncated or damaged file throws h5::H5Error with a message
// naming the file, the record and the problem.
#include "libdem/core/run_parameters.hpp"
#include "libdem/format/h5.hpp"
#include "libdem/format/records.hpp"
#include "libdem/format/schema.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dem {

class RunFileReader {
public:
    /// Opens and validates the header; a foreign, truncated or unknown-major file throws with a
    /// message naming the file and the problem.
    explicit RunFileReader(const std::string& path);

    SchemaVersion version() const { return version_; }
    std::size_t frameCount() const { return frame_steps_.size(); }
    const std::vector<std::int64_t>& frameSteps() const { return frame_steps_; }
    /// Frame k, reading that frame's rows alone (with its pairs from schema 1.5 on).
    Frame frame(std::size_t k) const;
    /// The same into `into`, every field overwritten and its buffers reused: a loop over frames
    /// that reads into one Frame allocates nothing after the first (MDAnalysis's Timestep). When
    /// it throws (a damaged frame), `into` holds a mixture of frames: read it again or drop it.
    void readFrame(std::size_t k, Frame& into) const;
    /// Whether frames carry their interacting pairs (schema 1.5 on).
    bool hasPairs() const { return has_pairs_; }
    /// Parameters as stored at creation, by name.
    std::map<std::string, ParameterValue> parameters() const;
    /// Time series of one observable.
    std::vector<double> observable(const std::string& name) const;
    std::vector<std::int64_t> observableSteps(const std::string& name) const;

    std::size_t checkpointCount() const { return checkpoint_steps_.size(); }
    const std::vector<std::int64_t>& checkpointSteps() const { return checkpoint_steps_; }
    /// Checkpoint k, reading that checkpoint's rows alone.
    Checkpoint checkpoint(std::size_t k) const;
    /// 1.4: relaxation checkpoints of a preparation that was checkpointed (a signal, or the
    /// wall-clock cadence); their step is the relaxation step, their particles the placement's.
    std::size_t preparationCheckpointCount() const { return preparation_steps_.size(); }
    Checkpoint preparationCheckpoint(std::size_t k) const;
    /// Whether the run has begun (false for a file whose preparation has not finished).
    bool hasRun() const { return !preparing_; }
    std::vector<Event> events() const;
    const std::string& path() const { return path_; }

private:
    std::string path_;
    h5::Handle file_;
    void readPairs(std::size_t k, const Particles& particles, std::vector<FramePair>& out) const;
    SchemaVersion version_;
    bool has_pairs_ = false;
    /// /particles/all's static data, read with the first frame (a cache behind the const frame():
    /// a reader is not for use from several threads at once).
    mutable std::optional<Particles> frame_static_;
    /// Buffers of one frame's reading (interleaved rows, pair tables, the duplicate-position
    /// table), kept from frame to frame for the same reason.
    struct FrameScratch {
        std::vector<double> position, velocity, force, pair_normal, pair_tangential;
        std::vector<std::int64_t> pair_ids;
        std::vector<std::uint32_t> slots;
    };
    mutable FrameScratch scratch_;
    std::vector<std::int64_t> frame_steps_;
    std::vector<std::int64_t> checkpoint_steps_;
    std::vector<std::int64_t> preparation_steps_;
    bool preparing_ = false;

    Checkpoint readCheckpoint(const std::string& table, const std::string& static_group,
                              const std::vector<std::int64_t>& steps, std::size_t k,
                              const std::string& what) const;
};

} // namespace dem
