#pragma once
// The protocol of a run: initial state (prepared or from a LAMMPS data file), set-up forces, shear
// steps to the target with sampling, frames and checkpoints written to the run file
// (fresh_run.cpp); restart from a checkpoint, in place or into a branch (restart_run.cpp);
// verification of a file by replay (verify_run.cpp). dem-sim is a thin command-line shell around
// these functions; what a run measured is read back from its file by libanalysis.
#include "libdem/core/observables.hpp"
#include "libdem/core/run_parameters.hpp"
#include "libdem/format/records.hpp"

#include <atomic>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace dem {

enum class StopReason { Done, AlreadyComplete, Signal };

struct RunReport {
    StopReason stop = StopReason::Done;
    int signal = 0;              ///< the signal that stopped the run
    std::int64_t steps_done = 0; ///< shear step at the end of the invocation
    std::int64_t steps_run = 0;  ///< steps this invocation integrated
    std::int64_t relaxation_steps = 0;
    double relaxed_kinetic_energy = 0.0;
    double wall_seconds = 0.0; ///< whole invocation
    /// The shear steps with their samples, frames and periodic checkpoints (as LAMMPS's "Loop
    /// time", which leaves out what follows a run, such as a write_restart).
    double shear_wall_seconds = 0.0;
    /// After them: the final checkpoint, the "stopped" event and the commit.
    double final_output_seconds = 0.0;
    /// Before them: set-up forces, the step-0 frame and checkpoint (LAMMPS's "Setup").
    double setup_wall_seconds = 0.0;
    std::int64_t neighbor_builds = 0;
    std::int64_t checkpoints_written = 0;
    std::string kernel;
    Observables last;
    std::vector<std::string> warnings;
};

struct RunHooks {
    /// Progress of a phase: "relax" or "shear", done and total (total 0 when open-ended).
    std::function<void(const std::string& phase, std::int64_t done, std::int64_t total)> progress;
    std::function<void(const std::string& message)> warn;
    /// Set asynchronously (signal handler) to the number of a signal: the run writes a
    /// checkpoint and stops at the next step boundary.
    const std::atomic<int>* stop_signal = nullptr;
};

/// A fresh run. `overwrite` allows replacing an existing output file; without it an existing file
/// that already holds this run at its target is reported as complete, and any other existing file
/// is an error. Throws std::exception with a one-line message.
RunReport runProtocol(RunParameters params, const RunFileMetadata& meta, bool overwrite,
                      const RunHooks& hooks = {});

struct RestartRequest {
    std::string file;                          ///< the run file to continue
    std::optional<std::size_t> checkpoint;     ///< default: the last one
    std::map<std::string, ParameterValue> set; ///< keys given on the command line
    bool record_changes = false;               ///< allow physics changes, recorded as events
    std::string out; ///< continue into this new file (needed before the last checkpoint)
    int threads = 1;
};

/// Continues a run from a checkpoint to its (possibly new) target, appending to the same file.
RunReport restartRun(const RestartRequest& request, const RunFileMetadata& meta,
                     const RunHooks& hooks = {});

struct VerifiedSegment {
    std::size_t from = 0, to = 0; ///< checkpoint indices
    std::int64_t from_step = 0, to_step = 0;
    bool identical = false;
    std::string difference; ///< what differed first, when not identical
};
/// Replays every segment between consecutive checkpoints and compares the stored state bit for bit.
std::vector<VerifiedSegment> verifyRun(const std::string& file);

} // namespace dem
