#pragma once
// The shear protocol of one run: initial state (prepared or from a LAMMPS data file), set-up forces,
// shear steps to the target with sampling and frames written to the run file, and the averages of
// the sampling window. dem-sim is a thin command-line shell around runProtocol.
#include "libdem/io/run_file.hpp"
#include "libdem/params/run_parameters.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace dem {

struct ContactTime {
    double seconds = 0.0;  ///< duration of a binary collision of the lightest pair [sqrt(m0/kn)]
    double steps = 0.0;    ///< the same in time steps
};
/// Linear spring-dashpot contact time pi / sqrt(kn/m_red - gamma_n^2/4) of the lightest pair.
ContactTime lightestPairContactTime(const Particles& p, const ContactParameters& c, double dt);

struct WindowAverage {
    std::string name;
    double mean = 0.0;
    std::size_t samples = 0;
};

struct RunReport {
    bool already_complete = false;
    std::int64_t steps_done = 0;      ///< shear steps at the end of the run
    std::int64_t steps_run = 0;       ///< steps this invocation integrated
    std::int64_t relaxation_steps = 0;
    double relaxed_kinetic_energy = 0.0;
    double wall_seconds = 0.0;        ///< whole invocation
    double shear_wall_seconds = 0.0;  ///< set-up forces and shear steps only
    std::int64_t neighbor_builds = 0;
    std::string kernel;
    std::vector<WindowAverage> window; ///< averages over window-start <= strain <= window-end
    Observables last;
    std::vector<std::string> warnings;
};

struct RunHooks {
    /// Progress of a phase: "relax" or "shear", done and total (total 0 when open-ended).
    std::function<void(const std::string& phase, std::int64_t done, std::int64_t total)> progress;
    std::function<void(const std::string& message)> warn;
};

/// Runs the whole protocol. `overwrite` allows replacing an existing output file; without it an
/// existing file that already holds this run at its target is reported as complete, and any
/// other existing file is an error. Throws std::exception with a one-line message.
RunReport runProtocol(const RunParameters& params, const RunFileMetadata& meta, bool overwrite,
                      const RunHooks& hooks = {});

/// Averages of each observable over samples whose strain lies in [from, to].
std::vector<WindowAverage> windowAverages(const RunFileReader& file, double from, double to);

} // namespace dem
