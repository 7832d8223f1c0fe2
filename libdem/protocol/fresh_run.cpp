#include "libdem/format/lammps_data.hpp"
#include "libdem/format/run_file.hpp"
#include "libdem/protocol/preparation.hpp"
#include "libdem/protocol/provenance.hpp"
#include "libdem/protocol/run_protocol.hpp"
#include "libdem/protocol/run_start.hpp"
#include "libdem/protocol/shear_loop.hpp"
#include "libdem/protocol/state_exchange.hpp"
#include "libdem/protocol/wall_clock.hpp"

#include <chrono>
#include <filesystem>
#include <numbers>
#include <stdexcept>

namespace dem {

RunReport runProtocol(RunParameters params, const RunFileMetadata& meta, bool overwrite,
                      const RunHooks& hooks) {
    params.validate();
    const auto t0 = Clock::now();
    RunReport report;
    if (std::filesystem::exists(params.out)) {
        if (overwrite) {
            std::filesystem::remove(params.out);
        } else {
            std::string state = "it is not a dem2d run file";
            try {
                RunFileReader file(params.out);
                if (!file.hasRun()) {
                    state = "it holds this run's unfinished preparation; continue it with "
                            "--restart " +
                            params.out;
                } else {
                    const std::int64_t reached =
                        file.checkpointCount() ? file.checkpointSteps().back() : -1;
                    const Checkpoint last = file.checkpoint(file.checkpointCount() - 1);
                    RunParameters stored = last.parameters;
                    stored.threads = params.threads;
                    if (samePhysics(stored, params) && reached >= params.targetStepFrom(0, 0.0)) {
                        report.stop = StopReason::AlreadyComplete;
                        report.steps_done = reached;
                        return report;
                    }
                    state = samePhysics(stored, params)
                                ? "it holds this run up to step " + std::to_string(reached) +
                                      "; continue it with --restart " + params.out
                                : "it holds a different run";
                }
            } catch (const std::exception&) {
                // `state` says what the file is, as far as it could be read
            }
            throw std::runtime_error(params.out + ": exists and " + state +
                                     " (or choose another --out, or pass --overwrite)");
        }
    }

    std::optional<RunFileWriter> writer;
    if (params.from_lammps.empty()) {
        Relaxation relaxation(preparationSettingsOf(params), params.contact);
        if (!relaxWithCheckpoints(relaxation, writer, params, meta, hooks, report)) {
            report.wall_seconds = secondsSince(t0);
            return report; // stopped by a signal: the relaxation is in the file
        }
        shearFromPrepared(relaxation, writer, params, meta, hooks, report);
        report.wall_seconds = secondsSince(t0);
        return report;
    }
    LammpsData d = readLammpsData(params.from_lammps);
    LeesEdwardsBox box(d.xhi - d.xlo, d.yhi - d.ylo, params.shear_rate, params.dt);
    box.setOrigin(d.xlo, d.ylo);
    box.setReference(0, d.xy, 0.0);
    // Resolve what the file defines, so /parameters describes the system that ran.
    params.n = static_cast<int>(d.particles.size());
    double area = 0.0;
    for (double r : d.particles.radius)
        area += std::numbers::pi * r * r;
    params.phi = area / box.area();
    Simulation sim(std::move(d.particles), box, params.contact, settingsOf(params));
    sim.importHistory({}); // as a prepared start does (a data file carries no springs)
    report.kernel = sim.forceField().kernelName();
    warnAboutTimeStep(sim, params, hooks, report);
    RunFileMetadata file_meta = meta;
    file_meta.kernel = report.kernel;
    writer.emplace(params.out, params, file_meta, sim.particles(), sim.box());
    writer->appendEvent(0, 0.0, "created", createdDetail(meta, params));
    startShear(sim, *writer, params, hooks, report);
    report.wall_seconds = secondsSince(t0);
    return report;
}

} // namespace dem
