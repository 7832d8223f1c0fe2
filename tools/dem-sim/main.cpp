// dem-sim: run the paper's shear protocol on a scene file, every key overridable on the command
// line.
#include "common/tool.hpp"
#include "progress.hpp"

#include "libanalysis/stats/window_statistics.hpp"
#include "libdem/engine/parallel/team.hpp"
#include "libdem/format/run_file_reader.hpp"
#include "libdem/protocol/run_protocol.hpp"

#include <boost/program_options.hpp>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <omp.h>
#include <sstream>

namespace {

std::atomic<int> g_stop_signal{0};
extern "C" void onStopSignal(int sig) {
    g_stop_signal.store(sig);
}

std::string readScene(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw dem::tool::UsageError(path + ": cannot read the scene file");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The threads a run uses: `requested`, or for 0 OMP_NUM_THREADS if set, else every CPU of the
/// process's affinity mask; more than those CPUs are cut to them with a warning (a thread beyond
/// the CPUs can only wait for the others at every step), unless `oversubscribe`.
int threadsToRun(int requested, bool oversubscribe) {
    const int cpus = dem::parallel::usableCpus();
    int threads = requested;
    if (threads == 0) {
        const char* env = std::getenv("OMP_NUM_THREADS");
        const int from_env = env ? std::atoi(env) : 0;
        threads = from_env > 0 ? from_env : cpus;
    }
    if (threads > cpus && !oversubscribe) {
        std::cerr << "dem-sim: warning: threads = " << threads << " exceeds the " << cpus
                  << " CPUs this process may use (its affinity mask): running " << cpus
                  << ", as more would only wait for each other (the results do not depend on "
                     "the count; --oversubscribe runs "
                  << threads << ")\n";
        threads = cpus;
    }
    return threads;
}

std::string recordedKeys() {
    std::string keys;
    for (const dem::ParameterSpec& spec : dem::parameterTable())
        if (spec.rule == dem::ChangeRule::Recorded)
            keys += (keys.empty() ? "" : ", ") + std::string(spec.name);
    return keys;
}

void printVerification(const std::vector<dem::VerifiedSegment>& segments, int& differing) {
    for (const auto& s : segments) {
        std::printf("checkpoint %zu (step %lld) -> %zu (step %lld): %s%s\n", s.from,
                    static_cast<long long>(s.from_step), s.to, static_cast<long long>(s.to_step),
                    s.identical ? "reproduced bit for bit" : "DIFFERS: ", s.difference.c_str());
        differing += s.identical ? 0 : 1;
    }
    std::printf("%zu segments verified, %d differ\n", segments.size(), differing);
}

void printSummary(const dem::RunReport& r, const dem::RunParameters& params, const std::string& out,
                  bool fresh) {
    std::printf("dem-sim %s  out=%s\n", DEM_VERSION, out.c_str());
    const dem::RunFileReader file(out);
    if (!file.hasRun()) { // stopped before the preparation finished
        std::printf("stopped by signal %d in the preparation, at relaxation step %lld; its "
                    "checkpoint is written, continue with --restart %s\n",
                    r.signal, static_cast<long long>(r.relaxation_steps), out.c_str());
        return;
    }
    if (r.stop == dem::StopReason::AlreadyComplete) {
        std::printf("already complete: %s holds this run at step %lld; nothing to do\n",
                    out.c_str(), static_cast<long long>(r.steps_done));
    } else {
        if (r.stop == dem::StopReason::Signal)
            std::printf("stopped by signal %d at step %lld; checkpoint written, continue with "
                        "--restart %s\n",
                        r.signal, static_cast<long long>(r.steps_done), out.c_str());
        std::printf("kernel: %s, threads: %d, shear start: %s\n", r.kernel.c_str(), params.threads,
                    params.shear_start.c_str());
        if (params.from_lammps.empty() && fresh)
            std::printf("prepared: %lld relaxation steps, KE/N = %.3g\n",
                        static_cast<long long>(r.relaxation_steps), r.relaxed_kinetic_energy);
        const double steps = static_cast<double>(r.steps_run);
        const double n = static_cast<double>(params.from_lammps.empty() && fresh ? params.n : 0);
        std::printf("shear: %lld steps, strain %.6g, %lld list builds, %.3f s (%.3g steps/s",
                    static_cast<long long>(r.steps_done), r.last.strain,
                    static_cast<long long>(r.neighbor_builds), r.shear_wall_seconds,
                    r.shear_wall_seconds > 0 ? steps / r.shear_wall_seconds : 0.0);
        if (n > 0 && r.shear_wall_seconds > 0)
            std::printf(", %.3g particle-steps/s", steps * n / r.shear_wall_seconds);
        std::printf("); set-up %.2f s; final checkpoint %.2f s; whole run %.2f s\n",
                    r.setup_wall_seconds, r.final_output_seconds, r.wall_seconds);
    }
    // What the run measured, read back from its file (libanalysis), over the window of the
    // parameters in force.
    const auto w = dem::analysis::windowStatistics(file, params.window_start, params.window_end);
    if (w.samples == 0) {
        std::printf("no samples in the window %.3g <= strain <= %.3g (set "
                    "--window-start/--window-end)\n",
                    params.window_start, params.window_end);
    } else {
        std::printf("window %.3g <= strain <= %.3g: %zu samples; mean +- standard error "
                    "(blocking; independent blocks):\n",
                    params.window_start, params.window_end, w.samples);
        for (const dem::analysis::ObservableStatistic& o : w.observables)
            std::printf("  %-28s %14.6e +- %.2e  (%zu blocks%s)\n", o.name.c_str(), o.estimate.mean,
                        o.estimate.error, o.estimate.blocks,
                        o.estimate.plateau ? "" : ", no plateau: a lower bound");
    }
}

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{"dem-sim", "dem-sim [SCENE] [--key value ...]",
                      "Runs the paper's shear protocol on a scene (a file of `key = value` lines "
                      "and/or --key value; the command line wins), continues a run from a "
                      "checkpoint, or verifies a run file by replay."};
    std::string scene_path;
    bool overwrite = false, quiet = false, record_change = false, keys = false,
         oversubscribe = false;
    std::string restart_file, verify_file;
    long long from_checkpoint = -1;
    t.options.add_options()(
        "scene", po::value(&scene_path),
        "scene file (config-file syntax: key = value); also the first positional argument")(
        "overwrite", po::bool_switch(&overwrite), "replace an existing output file")(
        "restart", po::value(&restart_file),
        "continue the run in FILE from its last checkpoint, appending to it; --steps/--strain set "
        "a new total target")("from-checkpoint", po::value(&from_checkpoint),
                              "with --restart: start from checkpoint K instead (needs --out NEW.h5 "
                              "unless K is the last)")(
        "change", po::bool_switch(&record_change),
        ("with --restart: allow physics keys (" + recordedKeys() +
         ") to change, recorded as events")
            .c_str())("verify", po::value(&verify_file),
                      "replay FILE from each checkpoint to the next and report whether the stored "
                      "state is reproduced bit for bit")(
        "keys", po::bool_switch(&keys), "print the scene keys as a Markdown table and exit")(
        "oversubscribe", po::bool_switch(&oversubscribe),
        "run as many threads as --threads asks even beyond the CPUs this process may use (to "
        "measure what that costs; the results are the same)")("quiet,q", po::bool_switch(&quiet),
                                                              "no progress output");
    const std::string units = " (units: d0, m0, kn, sqrt(m0/kn))";
    const po::options_description scene = dem::parameterOptions(
        "Scene keys (scene file `key = value`, or --key value)" + units, dem::KeyScope::Stored);
    const po::options_description invocation = dem::parameterOptions(
        "Invocation keys (not part of the run's physics)", dem::KeyScope::Invocation);
    t.options.add(scene).add(invocation);
    t.positional.add("scene", 1);

    return dem::tool::run(t, argc, argv, [&](po::variables_map& vm) {
        if (keys) {
            std::cout << dem::parameterTableMarkdown();
            return 0;
        }
        std::string scene_text;
        if (!scene_path.empty()) {
            scene_text = readScene(scene_path);
            std::istringstream in(scene_text);
            po::options_description file_keys;
            file_keys.add(scene).add(invocation);
            try {
                po::store(po::parse_config_file(in, file_keys, false), vm);
            } catch (const po::error& e) {
                throw dem::tool::UsageError(scene_path + ": " + e.what());
            }
        }
        dem::RunParameters params;
        std::vector<std::string> given;
        try {
            given = dem::applyOptions(params, vm);
            if (restart_file.empty() && verify_file.empty()) params.validate();
        } catch (const std::invalid_argument& e) {
            throw dem::tool::UsageError(e.what());
        }
        if (!restart_file.empty() && !scene_path.empty())
            throw dem::tool::UsageError(
                "--restart takes its parameters from the run file; give changes as --key value");

        if (!verify_file.empty()) {
            int differing = 0;
            printVerification(dem::verifyRun(verify_file), differing);
            return differing ? 4 : 0;
        }

        params.threads = threadsToRun(params.threads, oversubscribe);
        omp_set_num_threads(params.threads);
        std::signal(SIGINT, onStopSignal);
        std::signal(SIGTERM, onStopSignal);
        Progress progress(quiet);
        dem::RunHooks hooks;
        hooks.progress = [&](const std::string& phase, std::int64_t done, std::int64_t total) {
            progress.update(phase, done, total);
        };
        hooks.warn = [&](const std::string& m) {
            progress.finish();
            std::cerr << "dem-sim: warning: " << m << "\n";
        };
        hooks.stop_signal = &g_stop_signal;
        const char* user = std::getenv("USER");
        dem::RunFileMetadata meta{DEM_VERSION, DEM_BUILD_TYPE, scene_text, user ? user : "", ""};
        try {
            dem::RunReport r;
            std::string out = params.out;
            dem::RunParameters in_force = params;
            if (!restart_file.empty()) {
                dem::RestartRequest req;
                req.file = restart_file;
                if (from_checkpoint >= 0)
                    req.checkpoint = static_cast<std::size_t>(from_checkpoint);
                req.record_changes = record_change;
                req.threads = params.threads;
                if (std::find(given.begin(), given.end(), "out") != given.end())
                    req.out = params.out;
                for (const std::string& key : given)
                    if (dem::parameterSpec(key).scope == dem::KeyScope::Stored)
                        req.set[key] = dem::parameterSpec(key).get(params);
                out = req.out.empty() ? restart_file : req.out;
                r = dem::restartRun(req, meta, hooks);
                // The window of the parameters the run holds now.
                const dem::RunFileReader file(out);
                in_force = file.hasRun()
                               ? file.checkpoint(file.checkpointCount() - 1).parameters
                               : file.preparationCheckpoint(file.preparationCheckpointCount() - 1)
                                     .parameters;
                in_force.threads = params.threads;
            } else {
                r = dem::runProtocol(params, meta, overwrite, hooks);
            }
            progress.finish();
            printSummary(r, in_force, out, restart_file.empty());
            if (r.stop == dem::StopReason::Signal) return 128 + r.signal;
        } catch (...) {
            progress.finish();
            throw;
        }
        return 0;
    });
}
