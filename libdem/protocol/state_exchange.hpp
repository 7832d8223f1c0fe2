#pragma once
// Between a running Simulation and the plain records the run file stores: the engine hands the
// format a Frame or a Checkpoint and is rebuilt from one, so neither knows the other.
#include "libdem/core/run_parameters.hpp"
#include "libdem/engine/sim/simulation.hpp"
#include "libdem/format/records.hpp"

namespace dem {

/// The engine's settings a run's parameters ask for.
SimulationSettings settingsOf(const RunParameters& params);
/// The current state as a snapshot (p_i^(c) of the last sample).
Frame frameOf(const Simulation& sim);
/// The current state, springs and neighbour list as a checkpoint of a segment run with `params`
/// (its frame and sample counts are the writer's).
Checkpoint checkpointOf(const Simulation& sim, const RunParameters& params);
/// A Simulation continuing `cp` with `params` in `box` (cp's box, possibly at another rate or
/// step): its neighbour list and springs restored, so that it sums forces as the run that wrote
/// `cp`.
Simulation restore(const Checkpoint& cp, const RunParameters& params, const LeesEdwardsBox& box);

} // namespace dem
