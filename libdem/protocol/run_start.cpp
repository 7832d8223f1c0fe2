#include "libdem/protocol/run_start.hpp"

#include "libdem/engine/contact/force_field.hpp"
#include "libdem/protocol/provenance.hpp"
#include "libdem/protocol/shear_loop.hpp"
#include "libdem/protocol/state_exchange.hpp"
#include "libdem/protocol/wall_clock.hpp"

#include <chrono>

namespace dem {

PreparationSettings preparationSettingsOf(const RunParameters& params) {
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
    return prep;
}

bool relaxWithCheckpoints(Relaxation& relaxation, std::optional<RunFileWriter>& writer,
                          const RunParameters& params, const RunFileMetadata& meta,
                          const RunHooks& hooks, RunReport& report) {
    auto last_checkpoint = Clock::now();
    const auto progress = [&](std::int64_t step, double) {
        if (hooks.progress) hooks.progress("relax", step, 0);
    };
    while (true) {
        int signal = 0;
        // Asked after every relaxation step: a step is microseconds to milliseconds, so a signal
        // takes effect at once, and reading the clock costs nothing beside it.
        const bool relaxed = relaxation.run(
            [&] {
                signal = hooks.stop_signal ? hooks.stop_signal->load() : 0;
                return signal != 0 || (params.checkpoint_wall > 0.0 &&
                                       secondsSince(last_checkpoint) >= params.checkpoint_wall);
            },
            progress);
        if (relaxed) return true;
        if (!writer) {
            RunFileMetadata file_meta = meta;
            file_meta.kernel = ForceField(params.contact, params.dt).kernelName();
            writer.emplace(RunFileWriter::forPreparation(params.out, params, file_meta,
                                                         relaxation.simulation().particles()));
            writer->appendEvent(0, 0.0, "created", createdDetail(meta, params));
        }
        writer->appendPreparationCheckpoint(checkpointOf(relaxation.simulation(), params));
        ++report.checkpoints_written;
        if (signal != 0) {
            report.stop = StopReason::Signal;
            report.signal = signal;
            report.relaxation_steps = relaxation.step();
            writer->appendEvent(0, 0.0, "stopped",
                                Json{{"reason", "signal"},
                                     {"signal", signal},
                                     {"phase", "preparation"},
                                     {"relaxation_step", relaxation.step()}});
            writer->commit(false);
            return false;
        }
        writer->commit();
        last_checkpoint = Clock::now();
    }
}

void shearFromPrepared(const Relaxation& relaxation, std::optional<RunFileWriter>& writer,
                       const RunParameters& params, const RunFileMetadata& meta,
                       const RunHooks& hooks, RunReport& report) {
    PreparedState prepared = relaxation.finish();
    const LeesEdwardsBox box(prepared.box_length, prepared.box_length, params.shear_rate,
                             params.dt);
    Simulation sim(std::move(prepared.particles), box, params.contact, settingsOf(params));
    sim.importHistory(prepared.history);
    report.relaxation_steps = prepared.relaxation_steps;
    report.relaxed_kinetic_energy = prepared.kinetic_energy_per_particle;
    report.kernel = sim.forceField().kernelName();
    warnAboutTimeStep(sim, params, hooks, report);
    if (writer) {
        writer->beginRun(sim.particles(), sim.box());
    } else {
        RunFileMetadata file_meta = meta;
        file_meta.kernel = report.kernel;
        writer.emplace(params.out, params, file_meta, sim.particles(), sim.box());
        writer->appendEvent(0, 0.0, "created", createdDetail(meta, params));
    }
    writer->recordPreparation(prepared.relaxation_steps, prepared.kinetic_energy_per_particle);
    writer->appendEvent(
        0, 0.0, "prepared",
        Json{{"relaxation_steps", prepared.relaxation_steps},
             {"kinetic_energy_per_particle", prepared.kinetic_energy_per_particle}});
    startShear(sim, *writer, params, hooks, report);
}

void setAffineFlow(Particles& p, double rate) {
    double mass = 0.0, moment = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        mass += p.mass[i];
        moment += p.mass[i] * p.y[i];
    }
    const double y_c = moment / mass;
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.vx[i] = rate * (p.y[i] - y_c);
        p.vy[i] = 0.0;
        p.omega[i] = -0.5 * rate;
    }
}

void startShear(Simulation& sim, RunFileWriter& writer, const RunParameters& params,
                const RunHooks& hooks, RunReport& report) {
    const auto shear_start = Clock::now();
    if (params.shear_start == "affine") setAffineFlow(sim.particles(), sim.box().shearRate());
    sim.recordPairs(true);
    sim.setup(true);
    ShearLoop loop(sim, writer, params, hooks, report);
    loop.record(true);
    writer.appendEvent(0, 0.0, "shear-started",
                       Json{{"shear_rate", params.shear_rate}, {"start", params.shear_start}});
    loop.checkpoint();
    writer.commit();
    report.setup_wall_seconds = secondsSince(shear_start);
    runGuarded(loop, writer, sim, params.targetStepFrom(0, 0.0));
}

} // namespace dem
