#pragma once
// Every setting of a run, resolved (defaults filled in), as read from a scene file and the command
// line and as stored in the run file's /parameters group. Units: d0, m0, kn, sqrt(m0/kn).
#include "libdem/core/model_parameters.hpp"

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace dem {

struct RunParameters {
    // system and preparation
    int n = 8192;
    double phi = 0.80;
    double diameter_ratio = 1.4;
    std::uint64_t seed = 1;
    double relax_ke = 1e-8;
    double relax_drag = 0.5;
    std::int64_t relax_max_steps = 2000000;
    std::string from_lammps; ///< start from this LAMMPS data file instead of preparing
    // contact law
    ContactParameters contact;
    // shear protocol and integration
    double shear_rate = 1e-4;
    double strain = 10.0;    ///< target accumulated strain of the shear run
    std::int64_t steps = -1; ///< target shear steps; -1: derived from strain
    double dt = 2.5e-3;
    double skin = 0.3;
    double overlap_guard =
        0.6; ///< stop when a sampled overlap exceeds this fraction of d_ij; 0: off
    // sampling and output
    std::int64_t sample_interval = 1000;
    std::int64_t frame_interval = 0; ///< 0: first and last frame only
    double window_start = 8.0;
    double window_end = 10.0;
    int profile_bins = 0; ///< 0: bins about 2 d0 wide
    // checkpoints: whichever cadence comes first; every run also ends with one
    std::int64_t checkpoint_interval = 0; ///< steps; 0: off
    double checkpoint_strain = 0.0;       ///< strain; 0: off
    double checkpoint_wall = 600.0;       ///< wall-clock seconds; 0: off
    int threads = 1;
    std::string out = "run.h5";

    /// Shear steps a fresh run must reach.
    std::int64_t targetSteps() const;
    /// The step at which a run whose box is at `step` with accumulated `strain` reaches its target
    /// (`steps` if set, else the strain target at the current rate).
    std::int64_t targetStepFrom(std::int64_t step, double strain) const;
    /// Throws std::invalid_argument naming the offending key.
    void validate() const;
};

using ParameterValue = std::variant<std::int64_t, double, std::string>;
struct NamedParameter {
    std::string name;
    ParameterValue value;
};

/// The physics and protocol keys in file order (threads and out are not physics and are omitted,
/// so two runs that differ only in them have equal lists).
/// How a key may change when a run is restarted.
enum class ChangeRule {
    Free,     ///< targets, cadences, skin, output settings: no effect on the trajectory
    Recorded, ///< physics that may change at a restart, recorded as a parameter-changed event
    Fixed,    ///< defines the system (N, phi, dt, ...): never changes within a run
};
ChangeRule changeRule(const std::string& key);
std::vector<NamedParameter> physicsParameters(const RunParameters& p);
/// Set one physics key (the inverse of physicsParameters); throws on an unknown key or wrong type.
void setParameter(RunParameters& p, const NamedParameter& value);
std::string formatValue(const ParameterValue& v);
/// Physics keys as `key = value` lines (doubles with 17 digits, so text round-trips exactly).
std::string parametersToText(const RunParameters& p);
RunParameters parametersFromText(const std::string& text);

} // namespace dem
