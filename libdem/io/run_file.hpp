#pragma once
// The run file: one HDF5 file per run laid out after H5MD 1.1 and specified in
// schemas/run-file.md (schema version kSchemaMajor.kSchemaMinor, stored in
// /h5md/modules/dem2d@version). Frames are stored in ascending id order.
#include "libdem/io/h5.hpp"
#include "libdem/observe/observables.hpp"
#include "libdem/params/run_parameters.hpp"
#include "libdem/sim/simulation.hpp"

#include <map>
#include <string>
#include <vector>

namespace dem {

inline constexpr int kSchemaMajor = 1;
inline constexpr int kSchemaMinor = 0;
inline constexpr const char* kParticleGroup = "/particles/all";

struct RunFileMetadata {
    std::string creator_version; ///< dem2d version string
    std::string build_type;
    std::string scene_text;      ///< the scene file as given (empty without one)
};

class RunFileWriter {
public:
    /// Creates `path` (refusing to overwrite) with the H5MD header, the resolved parameters and the
    /// time-independent particle data (id, species, diameter, mass).
    RunFileWriter(const std::string& path, const RunParameters& params, const RunFileMetadata& meta,
                  const Simulation& sim);

    /// Appends a full snapshot of the current state; `pressure` is p_i^(c) by storage index.
    void appendFrame(const Simulation& sim, const std::vector<double>& pressure);
    void appendObservables(std::int64_t step, double time, const Observables& o);
    /// Records how the preparation ended, as attributes of /parameters.
    void recordPreparation(std::int64_t relaxation_steps, double kinetic_energy_per_particle);
    void flush();
    const std::string& path() const { return path_; }

private:
    struct TimeSeries {
        h5::Series step, time, value;
        void append(std::int64_t s, double t, const void* row) {
            step.append(&s);
            time.append(&t);
            value.append(row);
        }
    };
    TimeSeries makeSeries(hid_t group, const std::string& name, const std::vector<hsize_t>& tail,
                          hsize_t chunk_rows);

    std::string path_;
    std::size_t n_ = 0;
    h5::Handle file_;
    std::map<std::string, TimeSeries> frame_series_;
    std::vector<TimeSeries> observable_series_;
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
    /// Parameters as stored, by name.
    std::map<std::string, ParameterValue> parameters() const;
    /// Time series of one observable: (step, value).
    std::vector<double> observable(const std::string& name) const;
    std::vector<std::int64_t> observableSteps(const std::string& name) const;
    const std::string& path() const { return path_; }

private:
    std::string path_;
    h5::Handle file_;
    SchemaVersion version_;
    std::vector<std::int64_t> frame_steps_;
};

} // namespace dem
