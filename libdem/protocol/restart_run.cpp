#include "libdem/format/run_file.hpp"
#include "libdem/protocol/provenance.hpp"
#include "libdem/protocol/run_protocol.hpp"
#include "libdem/protocol/run_start.hpp"
#include "libdem/protocol/shear_loop.hpp"
#include "libdem/protocol/state_exchange.hpp"
#include "libdem/protocol/wall_clock.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace dem {

namespace {

/// A parameter's value as JSON: a number stays a number.
Json jsonValue(const ParameterValue& v) {
    return std::visit([](const auto& x) { return Json(x); }, v);
}

/// A restart of a file whose preparation has not finished: the relaxation continues from its
/// last checkpoint (the bits of a relaxation that never stopped), then the run starts as a fresh
/// one would, in the same file. Only free keys (targets, cadences) may change: the physics of the
/// preparation is the run's.
RunReport continuePreparation(const RestartRequest& request, const RunFileMetadata& meta,
                              const RunHooks& hooks, const RunFileReader& file,
                              Clock::time_point t0) {
    RunReport report;
    const std::size_t count = file.preparationCheckpointCount();
    if (count == 0)
        throw std::runtime_error(request.file + ": holds no checkpoint to restart from");
    if (request.checkpoint && *request.checkpoint + 1 != count)
        throw std::runtime_error(request.file + ": its preparation continues from its last "
                                                "checkpoint only (no --from-checkpoint)");
    if (!request.out.empty() && request.out != request.file)
        throw std::runtime_error(request.file + ": an unfinished preparation continues in its "
                                                "own file (no --out)");
    const Checkpoint cp = file.preparationCheckpoint(count - 1);
    RunParameters params = cp.parameters;
    std::vector<Json> changes;
    for (const auto& [key, value] : request.set) {
        const ParameterValue old_value = parameterSpec(key).get(params);
        RunParameters probe = params;
        setParameter(probe, {key, value});
        const ParameterValue new_value = parameterSpec(key).get(probe);
        if (old_value == new_value) continue;
        if (changeRule(key) != ChangeRule::Free)
            throw std::runtime_error(key + " = " + formatValue(new_value) + ": must stay " +
                                     formatValue(old_value) +
                                     " while the preparation is unfinished (change it at a later "
                                     "restart)");
        params = probe;
        changes.push_back(Json{{"key", key},
                               {"from", jsonValue(old_value)},
                               {"to", jsonValue(new_value)},
                               {"affects_trajectory", false}});
    }
    params.threads = request.threads;
    params.out = request.file;
    params.validate();
    Relaxation relaxation(preparationSettingsOf(params), params.contact, cp.particles, cp.box,
                          cp.contacts, cp.neighbor_list ? &*cp.neighbor_list : nullptr, cp.step);
    std::optional<RunFileWriter> writer;
    writer.emplace(RunFileWriter::append(request.file));
    Json restarted = restartedDetail(meta, count - 1, 0);
    restarted["phase"] = "preparation";
    restarted["relaxation_step"] = cp.step;
    writer->appendEvent(0, 0.0, "restarted", restarted);
    for (const Json& c : changes)
        writer->appendEvent(0, 0.0, "parameter-changed", c);
    if (relaxWithCheckpoints(relaxation, writer, params, meta, hooks, report))
        shearFromPrepared(relaxation, writer, params, meta, hooks, report);
    report.wall_seconds = secondsSince(t0);
    return report;
}

} // namespace

RunReport restartRun(const RestartRequest& request, const RunFileMetadata& meta,
                     const RunHooks& hooks) {
    const auto t0 = Clock::now();
    RunReport report;
    Checkpoint cp;
    std::size_t index = 0, count = 0;
    {
        RunFileReader file(request.file);
        if (!file.hasRun()) return continuePreparation(request, meta, hooks, file, t0);
        count = file.checkpointCount();
        if (count == 0)
            throw std::runtime_error(request.file + ": holds no checkpoint to restart from");
        index = request.checkpoint.value_or(count - 1);
        if (index >= count)
            throw std::runtime_error(request.file + ": checkpoint " + std::to_string(index) +
                                     " does not exist (file has " + std::to_string(count) + ")");
        cp = file.checkpoint(index);
    }
    const bool branch = !request.out.empty() && request.out != request.file;
    if (index + 1 < count && !branch)
        throw std::runtime_error(request.file + ": checkpoint " + std::to_string(index) +
                                 " is not the last (" + std::to_string(count - 1) +
                                 "); continue from it into a new file with --out");

    RunParameters params = cp.parameters;
    std::vector<Json> changes;
    for (const auto& entry : request.set) {
        const std::string& key = entry.first;
        const ParameterValue& value = entry.second;
        RunParameters probe = params;
        setParameter(probe, {key, value});
        const auto before = physicsParameters(params), after = physicsParameters(probe);
        auto it = std::find_if(before.begin(), before.end(),
                               [&](const NamedParameter& n) { return n.name == key; });
        const ParameterValue old_value = it->value;
        const ParameterValue new_value =
            std::find_if(after.begin(), after.end(), [&](const NamedParameter& n) {
                return n.name == key;
            })->value;
        if (old_value == new_value) continue;
        const ChangeRule rule = changeRule(key);
        if (rule == ChangeRule::Fixed)
            throw std::runtime_error(key + " is " + formatValue(old_value) + " in " + request.file +
                                     " and cannot change within a run (start a new run)");
        if (rule == ChangeRule::Recorded && !request.record_changes)
            throw std::runtime_error(key + " differs from the run's " + formatValue(old_value) +
                                     " (given " + formatValue(new_value) +
                                     "): pass --change to record it as a parameter change");
        params = probe;
        changes.push_back(Json{{"key", key},
                               {"from", jsonValue(old_value)},
                               {"to", jsonValue(new_value)},
                               {"affects_trajectory", rule == ChangeRule::Recorded}});
    }
    params.threads = request.threads;
    if (branch) params.out = request.out;
    params.validate();

    LeesEdwardsBox box = cp.box;
    if (params.shear_rate != box.shearRate()) box.changeShearRate(params.shear_rate);
    const std::int64_t target = params.targetStepFrom(cp.step, box.strain());
    if (target <= cp.step && !branch) {
        std::error_code ec;
        std::filesystem::remove(request.file + ".partial", ec); // a crashed writer's leftover
        report.stop = StopReason::AlreadyComplete;
        report.steps_done = cp.step;
        return report;
    }

    Simulation sim = restore(cp, params, box);
    const bool physics_changed = !samePhysics(params, cp.parameters);
    if (physics_changed)
        sim.setup(false); // forces of the new law at the restart state, as LAMMPS's run set-up
    report.kernel = sim.forceField().kernelName();
    warnAboutTimeStep(sim, params, hooks, report);

    std::optional<RunFileWriter> writer;
    if (branch) {
        RunFileMetadata file_meta = meta;
        file_meta.kernel = report.kernel;
        writer.emplace(request.out, params, file_meta, sim.particles(), sim.box());
        writer->appendEvent(cp.step, cp.time, "created",
                            branchedDetail(meta, params, request.file, index));
    } else {
        writer.emplace(RunFileWriter::append(request.file));
    }
    writer->appendEvent(cp.step, cp.time, "restarted", restartedDetail(meta, index, cp.step));
    for (const Json& c : changes)
        writer->appendEvent(cp.step, cp.time, "parameter-changed", c);
    ShearLoop loop(sim, *writer, params, hooks, report);
    loop.setLastCheckpointStep(cp.step);
    if (physics_changed || branch) {
        // The new segment starts from a checkpoint carrying its own parameters.
        loop.checkpoint();
        writer->commit();
    }
    runGuarded(loop, *writer, sim, target);
    report.wall_seconds = secondsSince(t0);
    return report;
}

} // namespace dem
