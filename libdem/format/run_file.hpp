#pragma once
// The run file: one HDF5 file per run laid out after H5MD 1.1 and specified in
// schemas/run-file.md (schema version kSchemaMajor.kSchemaMinor, stored in
// /h5md/modules/dem2d@version). Frames are stored in ascending id order.
//
// The file is event-sourced and crash-safe: the file at `path` is only ever replaced whole. A
// writer works on a private copy (`path.partial`) and `commit()` closes it, syncs it and renames
// it over `path`, so a run killed at any instant leaves `path` exactly as of its last commit.
// Every commit carries a checkpoint, so the committed file always ends in a restorable state.
#include "libdem/format/h5.hpp"
#include "libdem/engine/observe/observables.hpp"
#include "libdem/core/run_parameters.hpp"
#include "libdem/engine/sim/simulation.hpp"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dem {

inline constexpr int kSchemaMajor = 1;
inline constexpr int kSchemaMinor = 3;
inline constexpr const char* kParticleGroup = "/particles/all";

struct RunFileMetadata {
    std::string creator_version; ///< dem2d version string
    std::string build_type;
    std::string scene_text; ///< the scene file as given (empty without one)
    std::string author;     ///< who ran it (H5MD author name)
};

/// The full state of a run at one step: everything needed to continue it bit for bit.
struct Checkpoint {
    std::int64_t step = 0;
    double time = 0.0;
    double strain = 0.0;
    Particles particles; ///< positions, velocities, spins, forces and torques of `step`
    LeesEdwardsBox box;  ///< geometry, rate, dt, step and reference point
    std::vector<ContactRecord> contacts;
    /// The neighbour list in use (schema 1.1); absent in 1.0 files, where a restart builds afresh.
    std::optional<NeighborList::BuildRecord> neighbor_list;
    RunParameters parameters; ///< in force for the segment that ends at this checkpoint
    std::int64_t frames = 0;  ///< frame rows committed with it
    std::int64_t samples = 0; ///< observable rows committed with it
};

struct Event {
    std::int64_t step = 0;
    double time = 0.0;
    std::string wall_clock; ///< UTC, ISO 8601
    std::string kind;       ///< created, prepared, shear-started, parameter-changed, checkpoint,
                            ///< snapshot, restarted, stopped
    std::string detail;     ///< a JSON object
};

class RunFileWriter {
public:
    /// Starts a new run file (nothing is at `path` until the first commit; an existing file is
    /// refused). Writes the H5MD header, the resolved parameters and the static particle data.
    RunFileWriter(const std::string& path, const RunParameters& params, const RunFileMetadata& meta,
                  const Simulation& sim);
    /// Continues the committed file at `path` (restart): works on a fresh private copy.
    static RunFileWriter append(const std::string& path);
    RunFileWriter(RunFileWriter&&) noexcept;
    RunFileWriter& operator=(RunFileWriter&&) = delete;
    /// Drops uncommitted work (the private copy is removed).
    ~RunFileWriter();

    /// Appends a full snapshot of the current state; `pressure` is p_i^(c) by storage index.
    void appendFrame(const Simulation& sim, const std::vector<double>& pressure);
    void appendObservables(std::int64_t step, double time, const Observables& o);
    void appendEvent(std::int64_t step, double time, const std::string& kind,
                     const std::string& detail_json);
    /// Appends a checkpoint of `sim` run with `params` (and its event); returns its index.
    std::int64_t appendCheckpoint(const Simulation& sim, const RunParameters& params);
    /// Makes everything appended so far the file at `path` (atomically). With `keep_writing`, later
    /// appends go to a fresh private copy; without, the writer is finished.
    void commit(bool keep_writing = true);
    /// Drops everything appended since the last commit, then appends one event and commits it
    /// (a run that fails records why it stopped; its last checkpoint stays the file's end).
    void discardAndRecord(std::int64_t step, double time, const std::string& kind,
                          const std::string& detail_json);
    bool isOpen() const { return file_.valid(); }
    /// Records how the preparation ended, as attributes of /parameters.
    void recordPreparation(std::int64_t relaxation_steps, double kinetic_energy_per_particle);

    const std::string& path() const { return path_; }
    std::string workPath() const { return path_ + ".partial"; }

private:
    void appendNeighborList(const NeighborList::BuildRecord& list);
    RunFileWriter(std::string path, h5::Handle file);
    void openSeries();
    void closeSeries();

    struct TimeSeries {
        h5::Series step, time, value;
    };
    std::string path_;
    h5::Handle file_;
    std::size_t n_ = 0;
    std::map<std::string, TimeSeries> frame_series_; ///< position owns step/time; the rest share it
    std::vector<TimeSeries> observable_series_;
    std::map<std::string, h5::Series> checkpoint_series_;
    std::map<std::string, h5::Series> event_series_;
};

/// One stored snapshot.
struct Frame {
    std::int64_t step = 0;
    double time = 0.0;
    double xlo = 0.0, ylo = 0.0, lx = 0.0, ly = 0.0;
    double offset = 0.0;
    double shear_velocity = 0.0;
    Particles particles;
    std::vector<double> pressure;
};

struct SchemaVersion {
    int major = 0;
    int minor = 0;
};

class RunFileReader {
public:
    /// Opens and validates the header; a foreign, truncated or unknown-major file throws with a
    /// message naming the file and the problem.
    explicit RunFileReader(const std::string& path);

    SchemaVersion version() const { return version_; }
    std::size_t frameCount() const { return frame_steps_.size(); }
    const std::vector<std::int64_t>& frameSteps() const { return frame_steps_; }
    Frame frame(std::size_t k) const;
    /// Parameters as stored at creation, by name.
    std::map<std::string, ParameterValue> parameters() const;
    /// Time series of one observable.
    std::vector<double> observable(const std::string& name) const;
    std::vector<std::int64_t> observableSteps(const std::string& name) const;

    std::size_t checkpointCount() const { return checkpoint_steps_.size(); }
    const std::vector<std::int64_t>& checkpointSteps() const { return checkpoint_steps_; }
    Checkpoint checkpoint(std::size_t k) const;
    std::vector<Event> events() const;
    const std::string& path() const { return path_; }

private:
    std::string path_;
    h5::Handle file_;
    SchemaVersion version_;
    std::vector<std::int64_t> frame_steps_;
    std::vector<std::int64_t> checkpoint_steps_;
};

/// Escapes a string for a JSON string literal (without the quotes).
std::string jsonEscape(const std::string& s);
/// Current UTC time, ISO 8601.
std::string utcNow();

} // namespace dem
