#pragma once
// Writes a run file: one HDF5 file per run laid out after H5MD 1.1 and specified in
// schemas/run-file.md (schema kSchemaMajor.kSchemaMinor). The file is an append-only history:
// frames, observable samples, checkpoints and events are only ever appended.
//
// Crash safety: the file at `path` is only ever replaced whole (committed_file.hpp). The writer
// works on a private copy and commit() makes it the file, so a run killed at any instant leaves
// `path` exactly as of its last commit. Every commit carries a checkpoint, so the committed file
// always ends in a restorable state.
#include "libdem/core/observables.hpp"
#include "libdem/core/run_parameters.hpp"
#include "libdem/format/h5.hpp"
#include "libdem/format/json_text.hpp"
#include "libdem/format/records.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace dem {

class RunFileWriter {
public:
    /// Starts a new run file (nothing is at `path` until the first commit; an existing file is
    /// refused). Writes the H5MD header, the resolved parameters and the static particle data
    /// (ids, species, diameters, masses) of `particles`, in the box `box`.
    RunFileWriter(const std::string& path, const RunParameters& params, const RunFileMetadata& meta,
                  const Particles& particles, const LeesEdwardsBox& box);
    /// Starts a run file whose preparation is under way (schema 1.4): the header, parameters and
    /// events, and /preparation with the static data of the `placement` (its ids are not the run's:
    /// the prepared disks are renumbered). Frames and checkpoints come after beginRun().
    static RunFileWriter forPreparation(const std::string& path, const RunParameters& params,
                                        const RunFileMetadata& meta, const Particles& placement);
    /// The preparation has ended: adds the run's static data (of the prepared `particles`),
    /// frames, observables and checkpoints to this file.
    void beginRun(const Particles& particles, const LeesEdwardsBox& box);
    /// Continues the committed file at `path` (restart): works on a fresh private copy.
    static RunFileWriter append(const std::string& path);
    RunFileWriter(RunFileWriter&&) noexcept;
    RunFileWriter& operator=(RunFileWriter&&) = delete;
    /// Drops uncommitted work (the private copy is removed).
    ~RunFileWriter();

    /// Appends a snapshot (and its event).
    void appendFrame(const Frame& frame);
    void appendObservables(std::int64_t step, double time, const Observables& o);
    /// `detail` is stored as compact JSON text; one too long for the event table's cell throws
    /// (fit long strings first with fitStringWithin and eventDetailBytes()).
    void appendEvent(std::int64_t step, double time, const std::string& kind, const Json& detail);
    /// Appends a checkpoint (and its event); returns its index. Its frame and sample counts are
    /// the rows appended so far.
    std::int64_t appendCheckpoint(const Checkpoint& checkpoint);
    /// Appends a relaxation checkpoint to /preparation (`checkpoint.step` is the relaxation
    /// step; particles in placement ids) and its event; returns its index.
    std::int64_t appendPreparationCheckpoint(const Checkpoint& checkpoint);
    /// Makes everything appended so far the file at `path` (atomically). With `keep_writing`, later
    /// appends go to a fresh private copy; without, the writer is finished.
    void commit(bool keep_writing = true);
    /// Drops everything appended since the last commit, then appends one event and commits it
    /// (a run that fails records why it stopped; its last checkpoint stays the file's end).
    void discardAndRecord(std::int64_t step, double time, const std::string& kind,
                          const Json& detail);
    bool isOpen() const { return file_.valid(); }
    /// Records how the preparation ended, as attributes of /parameters.
    void recordPreparation(std::int64_t relaxation_steps, double kinetic_energy_per_particle);
    /// The most bytes an event's JSON detail may have.
    static std::size_t eventDetailBytes();

    const std::string& path() const { return path_; }
    std::string workPath() const;

private:
    using SeriesMap = std::map<std::string, h5::Series>;
    void appendNeighborList(SeriesMap& table, const NeighborListRecord& list);
    std::int64_t appendCheckpointRow(SeriesMap& table, const Checkpoint& c, std::int64_t frames,
                                     std::int64_t samples);
    RunFileWriter(std::string path, h5::Handle file);
    void startFile();
    static void writeHeader(hid_t f, const RunParameters& params, const RunFileMetadata& meta,
                            int minor);
    void createRunLayout(hid_t f, const Particles& particles, const LeesEdwardsBox& box,
                         bool with_pairs);
    void appendPairs(const Frame& frame);
    int fileMinor() const;
    static void createEvents(hid_t f);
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
    SeriesMap checkpoint_series_;
    SeriesMap preparation_series_; ///< /preparation/checkpoints, while a preparation is recorded
    SeriesMap pair_series_;        ///< /pairs (1.5), empty in older files
    std::map<std::string, h5::Series> event_series_;
};

/// Current UTC time, ISO 8601.
std::string utcNow();

} // namespace dem
