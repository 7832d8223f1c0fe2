#pragma once
// Every setting of a run, resolved (defaults filled in), as read from a scene file and the command
// line and as stored in the run file's /parameters group and with every checkpoint. Units: d0, m0,
// kn, sqrt(m0/kn).
//
// The keys live in one table (parameterTable()): name, default as written, unit, meaning, how the
// key may change at a restart, and the field it sets. The tools' options and --help, the scene-file
// and stored-text parser, the restart rules and the README's key table all come from it.
#include "libdem/core/model_parameters.hpp"

#include <boost/program_options/options_description.hpp>
#include <boost/program_options/variables_map.hpp>

#include <cstdint>
#include <functional>
#include <string>
#include <variant>
#include <vector>

namespace dem {

struct RunParameters {
    /// Every key at its table default.
    RunParameters();

    // system and preparation
    int n;
    double phi;
    double diameter_ratio;
    std::uint64_t seed;
    double relax_ke;
    double relax_drag;
    std::int64_t relax_max_steps;
    std::string from_lammps; ///< start from this LAMMPS data file instead of preparing
    // contact law
    ContactParameters contact;
    // shear protocol and integration
    double shear_rate;
    /// How shear starts at step 0: "rest" (the prepared packing at rest, or a LAMMPS data file's
    /// velocities and spins as given) or "affine" (v = (rate (y - y_c), 0), omega = -rate/2).
    std::string shear_start;
    double strain;      ///< target accumulated strain of the shear run
    std::int64_t steps; ///< target shear steps; -1: derived from strain
    double dt;
    double skin;
    double overlap_guard; ///< stop when a sampled overlap exceeds this fraction of d_ij; 0: off
    // sampling and output
    std::int64_t sample_interval;
    std::int64_t frame_interval; ///< 0: first and last frame only
    double frame_strain;         ///< strain between frames inside the window; 0: none by strain
    double window_start;
    double window_end;
    int profile_bins; ///< 0: bins about 2 d0 wide
    // checkpoints: whichever cadence comes first; every run also ends with one
    std::int64_t checkpoint_interval; ///< steps; 0: off
    double checkpoint_strain;         ///< strain; 0: off
    double checkpoint_wall;           ///< wall-clock seconds; 0: off
    // the invocation (not stored with checkpoints)
    int threads;
    std::string out;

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

/// How a key may change when a run is restarted.
enum class ChangeRule {
    Free,     ///< targets, cadences, skin, output settings: no effect on the trajectory
    Recorded, ///< physics that may change at a restart, recorded as a parameter-changed event
    Fixed,    ///< defines the system (N, phi, dt, ...): never changes within a run
};
/// Where a key is kept.
enum class KeyScope {
    Stored,     ///< physics and protocol: stored in /parameters and with every checkpoint
    Invocation, ///< this invocation only (threads, out): two runs differing in it are the same run
};

/// One row of the parameter table.
struct ParameterSpec {
    const char* name;
    const char* default_text; ///< as written in --help and the README ("0.80", "2.5e-3")
    const char* unit;         ///< "-" for a pure number
    const char* meaning;
    ChangeRule rule;
    KeyScope scope;
    std::function<ParameterValue(const RunParameters&)> get;
    /// Sets the field from a value of the key's type (an int64 is taken for a double key).
    std::function<void(RunParameters&, const ParameterValue&)> set;
    /// The key's value type (index into ParameterValue: int64, double, string).
    std::size_t type;
};

/// Every key, in file order (the stored ones first, as /parameters and the checkpoints' text
/// list them, then the invocation's).
const std::vector<ParameterSpec>& parameterTable();
/// The row of `name`; throws std::invalid_argument "unknown parameter 'name'".
const ParameterSpec& parameterSpec(const std::string& name);
ChangeRule changeRule(const std::string& key);
/// Value of `text` as the type of key `spec`; throws std::invalid_argument "key: 'text' is not
/// an integer|a number" for text that is not one, every character of it.
ParameterValue parseValue(const ParameterSpec& spec, const std::string& text);

/// The stored keys with their values, in file order.
std::vector<NamedParameter> physicsParameters(const RunParameters& p);
/// Set one key; throws on an unknown key or a value of the wrong type.
void setParameter(RunParameters& p, const NamedParameter& value);
/// The physics of two parameter sets agree: every key but the Free ones has the same value.
bool samePhysics(const RunParameters& a, const RunParameters& b);
/// A value as text: integers in full, doubles with 17 significant digits (round-trips exactly).
std::string formatValue(const ParameterValue& v);

/// Boost.Program_options options for the keys of `scope`, each taking its value as text, with
/// its default as written and its meaning and unit as help. The one description that both the
/// command line and `key = value` text are parsed with.
boost::program_options::options_description parameterOptions(const std::string& caption,
                                                             KeyScope scope);
/// Sets every key of `table` that `vm` holds from its text, except those still at their default
/// (so a key given nowhere keeps what `p` had). Returns the keys set.
std::vector<std::string> applyOptions(RunParameters& p,
                                      const boost::program_options::variables_map& vm);

/// Stored keys as `key = value` lines (doubles with 17 digits, so text round-trips exactly).
std::string parametersToText(const RunParameters& p);
/// The inverse of parametersToText, through the same parser as scene files; keys not in `text`
/// keep their defaults. Throws std::invalid_argument naming the line or key.
RunParameters parametersFromText(const std::string& text);
/// The key table as Markdown (| key | default | unit | meaning |), as in the README.
std::string parameterTableMarkdown();

} // namespace dem
