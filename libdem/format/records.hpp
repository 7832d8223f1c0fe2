#pragma once
// What a run file stores, as plain values: the format serialises these and nothing else (no
// engine object crosses into it, as OpenMM's State and GSD's frames). The writer takes them and
// the reader returns them; the protocol layer converts between them and a running Simulation.
// Units: d0, m0, kn, sqrt(m0/kn); particles in ascending id order.
#include "libdem/core/contact_record.hpp"
#include "libdem/core/frame_pair.hpp"
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/neighbor_list_record.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/core/run_parameters.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dem {

struct RunFileMetadata {
    std::string creator_version; ///< dem2d version string
    std::string build_type;
    std::string scene_text; ///< the scene file as given (empty without one)
    std::string author;     ///< who ran it (H5MD author name)
    std::string kernel;     ///< the pair kernel the run uses (/parameters@kernel)
};

/// One snapshot: the state of every particle and the box at one step.
struct Frame {
    std::int64_t step = 0;
    double time = 0.0;
    double xlo = 0.0, ylo = 0.0, lx = 0.0, ly = 0.0;
    double offset = 0.0;
    double shear_velocity = 0.0;
    Particles particles;
    std::vector<double> pressure; ///< p_i^(c), by particle
    /// The interacting pairs, ordered by (id_i, id_j); absent in files before schema 1.5.
    std::optional<std::vector<FramePair>> pairs;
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
    std::optional<NeighborListRecord> neighbor_list;
    RunParameters parameters; ///< in force for the segment that ends at this checkpoint
    /// Frame and observable rows committed with it: read from files; on writing, the writer
    /// records its own row counts instead.
    std::int64_t frames = 0;
    std::int64_t samples = 0;
};

struct Event {
    std::int64_t step = 0;
    double time = 0.0;
    std::string wall_clock; ///< UTC, ISO 8601
    std::string kind;       ///< created, prepared, shear-started, parameter-changed, checkpoint,
                            ///< snapshot, restarted, stopped
    std::string detail;     ///< a JSON object
};

} // namespace dem
