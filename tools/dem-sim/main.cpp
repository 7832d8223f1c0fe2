// dem-sim: run the paper's shear protocol on a scene file, every key overridable on the command
// line.
#include "progress.hpp"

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

namespace po = boost::program_options;

namespace {

po::options_description sceneOptions(dem::RunParameters& p) {
    po::options_description o(
        "Scene keys (scene file `key = value`, or --key value; units: d0, m0, kn, sqrt(m0/kn))");
    o.add_options()("N", po::value(&p.n)->default_value(p.n),
                    "number of disks, 50:50 small/large [-]")(
        "phi", po::value(&p.phi)->default_value(p.phi),
        "packing fraction of the prepared system [-]")(
        "diameter-ratio", po::value(&p.diameter_ratio)->default_value(p.diameter_ratio),
        "large/small diameter [-]")("seed", po::value(&p.seed)->default_value(p.seed),
                                    "random placement seed [-]")(
        "relax-ke", po::value(&p.relax_ke)->default_value(p.relax_ke),
        "relaxation ends when sum m v^2/2N < this [kn d0^2]")(
        "relax-drag", po::value(&p.relax_drag)->default_value(p.relax_drag),
        "viscous drag during relaxation [m0 sqrt(kn/m0)]")(
        "relax-max-steps", po::value(&p.relax_max_steps)->default_value(p.relax_max_steps),
        "give up relaxation after this many steps [-]")(
        "from-lammps", po::value(&p.from_lammps)->default_value(p.from_lammps),
        "start from this LAMMPS data file (atom_style sphere) instead of preparing")(
        "kn", po::value(&p.contact.kn)->default_value(p.contact.kn), "normal spring constant [kn]")(
        "kt", po::value(&p.contact.kt)->default_value(p.contact.kt),
        "tangential spring constant [kn]")("mu",
                                           po::value(&p.contact.mu)->default_value(p.contact.mu),
                                           "friction coefficient mu_p [-]")(
        "gamma-n", po::value(&p.contact.gamma_n)->default_value(p.contact.gamma_n),
        "normal damping rate, eta_n = m_red gamma_n [sqrt(kn/m0)]")(
        "attraction", po::value(&p.contact.attraction)->default_value(p.contact.attraction),
        "attraction parameter a; f_c = a kn d0 [-]")(
        "shear-rate", po::value(&p.shear_rate)->default_value(p.shear_rate),
        "shear rate [sqrt(kn/m0)]")("strain", po::value(&p.strain)->default_value(p.strain),
                                    "target accumulated strain of the shear run [-]")(
        "steps", po::value(&p.steps)->default_value(p.steps),
        "target shear steps (total for the run); -1: from strain [-]")(
        "dt", po::value(&p.dt)->default_value(p.dt), "time step [sqrt(m0/kn)]")(
        "skin", po::value(&p.skin)->default_value(p.skin), "Verlet skin [d0] (max if N>=32768)")(
        "overlap-guard", po::value(&p.overlap_guard)->default_value(p.overlap_guard),
        "stop when a sampled overlap exceeds this fraction of d_ij; 0: off [-]")(
        "sample-interval", po::value(&p.sample_interval)->default_value(p.sample_interval),
        "steps between observable samples [-]")(
        "frame-interval", po::value(&p.frame_interval)->default_value(p.frame_interval),
        "steps between snapshot frames; 0: first and last only [-]")(
        "window-start", po::value(&p.window_start)->default_value(p.window_start),
        "sampling window start [strain]")("window-end",
                                          po::value(&p.window_end)->default_value(p.window_end),
                                          "sampling window end [strain]")(
        "profile-bins", po::value(&p.profile_bins)->default_value(p.profile_bins),
        "bins of V_x(y) for the kinetic stress; 0: about 2 d0 wide [-]")(
        "checkpoint-interval",
        po::value(&p.checkpoint_interval)->default_value(p.checkpoint_interval),
        "steps between checkpoints; 0: off [-]")(
        "checkpoint-strain", po::value(&p.checkpoint_strain)->default_value(p.checkpoint_strain),
        "strain between checkpoints; 0: off [-]")(
        "checkpoint-wall", po::value(&p.checkpoint_wall)->default_value(p.checkpoint_wall),
        "wall-clock seconds between checkpoints; 0: off [s]")(
        "threads", po::value(&p.threads)->default_value(p.threads), "OpenMP threads [-]")(
        "out", po::value(&p.out)->default_value(p.out), "output run file (HDF5)");
    return o;
}

std::atomic<int> g_stop_signal{0};
extern "C" void onStopSignal(int sig) {
    g_stop_signal.store(sig);
}

std::string readScene(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot read the scene file");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

} // namespace

int main(int argc, char** argv) {
    dem::RunParameters params;
    std::string scene_path;
    bool overwrite = false, quiet = false, record_change = false;
    std::string restart_file, verify_file;
    long long from_checkpoint = -1;
    po::options_description cli("dem-sim [SCENE] [--key value ...]\n\nCommand-line options");
    cli.add_options()("help,h", "print this help")(
        "scene", po::value(&scene_path),
        "scene file (config-file syntax: key = value); also the first positional argument")(
        "overwrite", po::bool_switch(&overwrite), "replace an existing output file")(
        "restart", po::value(&restart_file),
        "continue the run in FILE from its last checkpoint, appending to it; --steps/--strain set "
        "a new total target")("from-checkpoint", po::value(&from_checkpoint),
                              "with --restart: start from checkpoint K instead (needs --out NEW.h5 "
                              "unless K is the last)")(
        "change", po::bool_switch(&record_change),
        "with --restart: allow physics keys (shear-rate, attraction, kn, kt, mu, gamma-n) to "
        "change, recorded as events")("verify", po::value(&verify_file),
                                      "replay FILE from each checkpoint to the next and report "
                                      "whether the stored state is reproduced bit for bit")(
        "quiet,q", po::bool_switch(&quiet), "no progress output");
    po::options_description scene = sceneOptions(params);
    po::options_description all;
    all.add(cli).add(scene);
    po::positional_options_description positional;
    positional.add("scene", 1);

    std::string scene_text;
    po::variables_map vm;
    try {
        po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(),
                  vm);
        if (vm.count("help")) {
            std::cout << cli << "\n" << scene << "\n";
            return 0;
        }
        if (vm.count("scene")) {
            scene_path = vm["scene"].as<std::string>();
            scene_text = readScene(scene_path);
            std::istringstream in(scene_text);
            try {
                po::store(po::parse_config_file(in, scene, false), vm);
            } catch (const po::error& e) {
                throw std::runtime_error(scene_path + ": " + e.what());
            }
        }
        po::notify(vm);
        if (restart_file.empty() && verify_file.empty()) params.validate();
        if (!restart_file.empty() && !scene_path.empty())
            throw std::runtime_error(
                "--restart takes its parameters from the run file; give changes as --key value");
    } catch (const std::exception& e) {
        std::cerr << "dem-sim: error: " << e.what() << "\n";
        return 2;
    }

    if (!verify_file.empty()) {
        try {
            const auto segments = dem::verifyRun(verify_file);
            int bad = 0;
            for (const auto& s : segments) {
                std::printf(
                    "checkpoint %zu (step %lld) -> %zu (step %lld): %s%s\n", s.from,
                    static_cast<long long>(s.from_step), s.to, static_cast<long long>(s.to_step),
                    s.identical ? "reproduced bit for bit" : "DIFFERS: ", s.difference.c_str());
                bad += s.identical ? 0 : 1;
            }
            std::printf("%zu segments verified, %d differ\n", segments.size(), bad);
            return bad ? 4 : 0;
        } catch (const std::exception& e) {
            std::cerr << "dem-sim: error: " << e.what() << "\n";
            return 1;
        }
    }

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
    dem::RunFileMetadata meta{DEM_VERSION, DEM_BUILD_TYPE, scene_text, user ? user : ""};
    try {
        dem::RunReport r;
        std::string out = params.out;
        if (!restart_file.empty()) {
            dem::RestartRequest req;
            req.file = restart_file;
            if (from_checkpoint >= 0) req.checkpoint = static_cast<std::size_t>(from_checkpoint);
            req.record_changes = record_change;
            req.threads = params.threads;
            if (!vm["out"].defaulted()) req.out = params.out;
            const auto all_keys = dem::physicsParameters(params);
            for (const auto& key : all_keys)
                if (vm.count(key.name) && !vm[key.name].defaulted()) req.set[key.name] = key.value;
            out = req.out.empty() ? restart_file : req.out;
            r = dem::restartRun(req, meta, hooks);
        } else {
            r = dem::runProtocol(params, meta, overwrite, hooks);
        }
        progress.finish();
        std::printf("dem-sim %s  out=%s\n", DEM_VERSION, out.c_str());
        if (r.stop == dem::StopReason::AlreadyComplete) {
            std::printf("already complete: %s holds this run at step %lld; nothing to do\n",
                        out.c_str(), static_cast<long long>(r.steps_done));
        } else {
            if (r.stop == dem::StopReason::Signal)
                std::printf("stopped by signal %d at step %lld; checkpoint written, continue with "
                            "--restart %s\n",
                            r.signal, static_cast<long long>(r.steps_done), out.c_str());
            std::printf("kernel: %s, threads: %d\n", r.kernel.c_str(), params.threads);
            if (params.from_lammps.empty() && restart_file.empty())
                std::printf("prepared: %lld relaxation steps, KE/N = %.3g\n",
                            static_cast<long long>(r.relaxation_steps), r.relaxed_kinetic_energy);
            const double steps = static_cast<double>(r.steps_run);
            const double n = static_cast<double>(
                params.from_lammps.empty() && restart_file.empty() ? params.n : 0);
            std::printf("shear: %lld steps, strain %.6g, %lld list builds, %.3f s (%.3g steps/s",
                        static_cast<long long>(r.steps_done), r.last.strain,
                        static_cast<long long>(r.neighbor_builds), r.shear_wall_seconds,
                        r.shear_wall_seconds > 0 ? steps / r.shear_wall_seconds : 0.0);
            if (n > 0 && r.shear_wall_seconds > 0)
                std::printf(", %.3g particle-steps/s", steps * n / r.shear_wall_seconds);
            std::printf("); set-up %.2f s; final checkpoint %.2f s; whole run %.2f s\n",
                        r.setup_wall_seconds, r.final_output_seconds, r.wall_seconds);
        }
        const bool any = std::any_of(r.window.begin(), r.window.end(),
                                     [](const auto& a) { return a.samples > 0; });
        if (!any) {
            std::printf("no samples in the window %.3g <= strain <= %.3g (set "
                        "--window-start/--window-end)\n",
                        params.window_start, params.window_end);
        } else {
            std::printf("window %.3g <= strain <= %.3g averages:\n", params.window_start,
                        params.window_end);
            for (const dem::WindowAverage& a : r.window)
                std::printf("  %-28s %14.6e  (%zu samples)\n", a.name.c_str(), a.mean, a.samples);
        }
        if (r.stop == dem::StopReason::Signal) return 128 + r.signal;
    } catch (const std::exception& e) {
        progress.finish();
        std::cerr << "dem-sim: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
