#include "libdem/format/lammps_data.hpp"
#include "libdem/format/run_file.hpp"
#include "libdem/protocol/preparation.hpp"
#include "libdem/protocol/provenance.hpp"
#include "libdem/protocol/run_protocol.hpp"
#include "libdem/protocol/shear_loop.hpp"
#include "libdem/protocol/state_exchange.hpp"

#include <chrono>
#include <filesystem>
#include <numbers>
#include <stdexcept>

namespace dem {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct InitialState {
    Particles particles;
    LeesEdwardsBox box;
    std::vector<ContactRecord> history;
    std::int64_t relaxation_steps = 0;
    double relaxed_ke = 0.0;
};

InitialState initialState(RunParameters& params, const RunHooks& hooks) {
    InitialState s;
    if (!params.from_lammps.empty()) {
        LammpsData d = readLammpsData(params.from_lammps);
        s.particles = std::move(d.particles);
        s.box = LeesEdwardsBox(d.xhi - d.xlo, d.yhi - d.ylo, params.shear_rate, params.dt);
        s.box.setOrigin(d.xlo, d.ylo);
        s.box.setReference(0, d.xy, 0.0);
        // Resolve what the file defines, so /parameters describes the system that ran.
        params.n = static_cast<int>(s.particles.size());
        double area = 0.0;
        for (double r : s.particles.radius)
            area += std::numbers::pi * r * r;
        params.phi = area / s.box.area();
        return s;
    }
    PreparationSettings prep;
    prep.n = params.n;
    prep.phi = params.phi;
    prep.diameter_ratio = params.diameter_ratio;
    prep.seed = params.seed;
    prep.ke_threshold = params.relax_ke;
    prep.drag = params.relax_drag;
    prep.max_steps = params.relax_max_steps;
    prep.skin = params.skin;
    prep.dt = params.dt;
    PreparedState prepared = prepare(prep, params.contact, [&](std::int64_t step, double) {
        if (hooks.progress) hooks.progress("relax", step, 0);
    });
    s.particles = std::move(prepared.particles);
    s.box = LeesEdwardsBox(prepared.box_length, prepared.box_length, params.shear_rate, params.dt);
    s.history = std::move(prepared.history);
    s.relaxation_steps = prepared.relaxation_steps;
    s.relaxed_ke = prepared.kinetic_energy_per_particle;
    return s;
}

} // namespace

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
            } catch (const std::exception&) {
            }
            throw std::runtime_error(params.out + ": exists and " + state +
                                     " (or choose another --out, or pass --overwrite)");
        }
    }

    InitialState init = initialState(params, hooks);
    Simulation sim(std::move(init.particles), init.box, params.contact, settingsOf(params));
    sim.importHistory(init.history);
    report.relaxation_steps = init.relaxation_steps;
    report.relaxed_kinetic_energy = init.relaxed_ke;
    report.kernel = sim.forceField().kernelName();
    warnAboutTimeStep(sim, params, hooks, report);

    RunFileMetadata file_meta = meta;
    file_meta.kernel = report.kernel;
    RunFileWriter writer(params.out, params, file_meta, sim.particles(), sim.box());
    writer.appendEvent(0, 0.0, "created", createdDetail(meta, params));
    if (params.from_lammps.empty()) {
        writer.recordPreparation(init.relaxation_steps, init.relaxed_ke);
        writer.appendEvent(0, 0.0, "prepared",
                           Json{{"relaxation_steps", init.relaxation_steps},
                                {"kinetic_energy_per_particle", init.relaxed_ke}});
    }
    const auto shear_start = Clock::now();
    sim.setup(true);
    ShearLoop loop(sim, writer, params, hooks, report);
    loop.record(true);
    writer.appendEvent(0, 0.0, "shear-started", Json{{"shear_rate", params.shear_rate}});
    loop.checkpoint();
    writer.commit();
    report.setup_wall_seconds = secondsSince(shear_start);
    runGuarded(loop, writer, sim, params.targetStepFrom(0, 0.0));
    report.wall_seconds = secondsSince(t0);
    return report;
}

} // namespace dem
