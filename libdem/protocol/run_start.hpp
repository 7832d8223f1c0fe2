#pragma once
// The start of a run that is prepared here: the relaxation, checkpointed into the run file when a
// signal arrives or checkpoint-wall seconds pass (schema 1.4, /preparation), and the start of the
// shear run from the prepared state. Shared by a fresh run and by a restart that continues an
// unfinished preparation.
#include "libdem/core/run_parameters.hpp"
#include "libdem/format/run_file_writer.hpp"
#include "libdem/protocol/preparation.hpp"
#include "libdem/protocol/run_protocol.hpp"

#include <optional>

namespace dem {

PreparationSettings preparationSettingsOf(const RunParameters& params);

/// Relaxes `relaxation` to the end. At a signal, or every checkpoint-wall seconds (0: never), it
/// appends a relaxation checkpoint to `writer`, which it starts (RunFileWriter::forPreparation)
/// when it has none, and commits it. Returns false when a signal stopped it: the checkpoint and a
/// `stopped` event are committed, and `report` says which signal.
bool relaxWithCheckpoints(Relaxation& relaxation, std::optional<RunFileWriter>& writer,
                          const RunParameters& params, const RunFileMetadata& meta,
                          const RunHooks& hooks, RunReport& report);

/// The shear run from a finished relaxation: the prepared state into `writer` (begun on the file
/// of the preparation, or a new file), the `prepared` event, set-up forces, the frame and
/// checkpoint of step 0, then the steps to the target.
void shearFromPrepared(const Relaxation& relaxation, std::optional<RunFileWriter>& writer,
                       const RunParameters& params, const RunFileMetadata& meta,
                       const RunHooks& hooks, RunReport& report);

/// The affine start (shear-start = affine): every disk gets the mean flow the Lees-Edwards images
/// impose, v_x = rate (y - y_c), v_y = 0, and the spin of that flow, omega = -rate/2 (clockwise
/// for rate > 0), with y_c = sum m_i y_i / sum m_i (sums in storage order), so that the total
/// momentum is zero to rounding. Units: d0, sqrt(m0/kn).
void setAffineFlow(Particles& p, double rate);

/// The shear run's start on `writer`, whose file holds the run's layout: the start's velocities
/// (shear-start), set-up forces, the frame, event and checkpoint of step 0 (committed), then the
/// steps to the target.
void startShear(Simulation& sim, RunFileWriter& writer, const RunParameters& params,
                const RunHooks& hooks, RunReport& report);

} // namespace dem
