#include "libdem/protocol/run_protocol.hpp"

#include "libdem/format/lammps_data.hpp"
#include "libdem/protocol/preparation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace dem {
namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string hostName() {
    char buf[256] = {};
    if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
    return buf;
}

std::string quoted(const std::string& s) {
    std::string out;
    out.reserve(s.size() + 2);
    out += '"';
    out += jsonEscape(s);
    out += '"';
    return out;
}

std::string jsonValue(const ParameterValue& v) {
    if (const auto* s = std::get_if<std::string>(&v)) return quoted(*s);
    return formatValue(v);
}

/// The physics of two parameter sets agree (targets and cadences aside).
bool samePhysics(const RunParameters& a, const RunParameters& b) {
    const auto pa = physicsParameters(a), pb = physicsParameters(b);
    for (std::size_t k = 0; k < pa.size(); ++k)
        if (changeRule(pa[k].name) != ChangeRule::Free && pa[k].value != pb[k].value) return false;
    return true;
}

Simulation restore(const Checkpoint& cp, const RunParameters& params, const LeesEdwardsBox& box) {
    SimulationSettings settings;
    settings.skin = params.skin;
    settings.profile_bins = params.profile_bins;
    settings.max_overlap_fraction = params.overlap_guard;
    Simulation sim(cp.particles, box, params.contact, settings);
    if (cp.neighbor_list) sim.restoreNeighborList(*cp.neighbor_list);
    if (sim.forceField().needsHistory()) sim.importHistory(cp.contacts);
    return sim;
}

/// The shear steps of one invocation, from the simulation's current step to `target`.
class ShearLoop {
public:
    ShearLoop(Simulation& sim, RunFileWriter& writer, const RunParameters& params,
              const RunHooks& hooks, RunReport& report)
        : sim_(sim), writer_(writer), params_(params), hooks_(hooks), report_(report) {}

    void run(std::int64_t target) {
        const auto start = Clock::now();
        auto last_checkpoint = start;
        double last_checkpoint_strain = sim_.box().strain();
        const std::int64_t cadence = checkCadence(sim_.particleCount());
        while (sim_.stepCount() < target) {
            // The steps that need nothing but the step itself run as one (Simulation::advance).
            const std::int64_t step =
                nextStepToWatch(sim_.stepCount() + 1, target, cadence, last_checkpoint_strain);
            const bool frame = isFrameStep(step, target);
            const bool sample = isSampleStep(step, target);
            // A step watched only for progress, the wall clock or the signal runs with the quiet
            // ones (the same bits): Simulation::step() would run it outside the team, which cost
            // two threads 170 us against 67 us for a team step at N = 8192.
            const std::int64_t quiet = step - sim_.stepCount() - (sample ? 1 : 0);
            if (quiet > 0) {
                sim_.advance(quiet);
                report_.steps_run += quiet;
            }
            if (sample) {
                sim_.step(true);
                ++report_.steps_run;
                if (!std::isfinite(sim_.observables().kinetic_energy))
                    throw std::runtime_error("non-finite kinetic energy at shear step " +
                                             std::to_string(step));
                record(frame);
            }
            if (hooks_.progress && (step % kProgressSteps == 0 || step == target))
                hooks_.progress("shear", step, target);
            if (step == target) break;
            if (hooks_.stop_signal && hooks_.stop_signal->load() != 0) {
                report_.stop = StopReason::Signal;
                report_.signal = hooks_.stop_signal->load();
                checkpoint();
                event("stopped", "{\"reason\": \"signal\", \"signal\": " +
                                     std::to_string(report_.signal) + "}");
                writer_.commit(false);
                break;
            }
            const bool due = checkpointDue(step, sim_.box(), last_checkpoint_strain) ||
                             (params_.checkpoint_wall > 0.0 &&
                              secondsSince(last_checkpoint) >= params_.checkpoint_wall);
            if (due) {
                checkpoint();
                writer_.commit();
                last_checkpoint = Clock::now();
                last_checkpoint_strain = sim_.box().strain();
            }
        }
        report_.shear_wall_seconds += secondsSince(start);
        const auto end_of_loop = Clock::now();
        if (report_.stop == StopReason::Done) {
            checkpoint();
            event("stopped", "{\"reason\": \"done\"}");
            writer_.commit(false);
        }
        report_.final_output_seconds += secondsSince(end_of_loop);
        report_.steps_done = sim_.stepCount();
        report_.neighbor_builds = sim_.neighborList().buildCount();
        report_.last = sim_.observables();
    }

    /// Steps between two looks at the wall clock and the stop signal: kProgressSteps, fewer for
    /// large systems, so that a signal is answered within about 2e6
    /// particle-steps (a fraction of a second).
    static std::int64_t checkCadence(std::size_t particles) {
        const std::int64_t by_size =
            static_cast<std::int64_t>((std::size_t{1} << 21) / std::max<std::size_t>(1, particles));
        return std::clamp<std::int64_t>(by_size, 1, kProgressSteps);
    }
    static constexpr std::int64_t kProgressSteps = 256; ///< a progress line every so many steps
    bool isFrameStep(std::int64_t step, std::int64_t target) const {
        return step == target || (params_.frame_interval > 0 && step % params_.frame_interval == 0);
    }
    bool isSampleStep(std::int64_t step, std::int64_t target) const {
        return isFrameStep(step, target) || step % params_.sample_interval == 0;
    }
    /// A checkpoint by step count or by strain is due after `step` (the box at that step).
    bool checkpointDue(std::int64_t step, const LeesEdwardsBox& box,
                       double last_checkpoint_strain) const {
        return (params_.checkpoint_interval > 0 && step % params_.checkpoint_interval == 0) ||
               (params_.checkpoint_strain > 0.0 &&
                std::fabs(box.strain() - last_checkpoint_strain) >= params_.checkpoint_strain);
    }
    /// The first step from `from` on that samples, writes a frame or a checkpoint by count or
    /// strain, ends the run, or is a multiple of `cadence` (progress, wall clock, signal); the
    /// steps before it need nothing but stepping.
    std::int64_t nextStepToWatch(std::int64_t from, std::int64_t target, std::int64_t cadence,
                                 double last_checkpoint_strain) const {
        LeesEdwardsBox probe = sim_.box(); // the strain of a step, as the box will compute it
        for (std::int64_t step = from;; ++step) {
            probe.setStep(step);
            if (step >= target || step % cadence == 0 || step % kProgressSteps == 0 ||
                isSampleStep(step, target) || checkpointDue(step, probe, last_checkpoint_strain))
                return step;
        }
    }

    void record(bool frame) {
        const std::int64_t step = sim_.stepCount();
        writer_.appendObservables(step, time(), sim_.observables());
        if (frame) writer_.appendFrame(sim_, sim_.particlePressure());
    }
    void checkpoint() {
        writer_.appendCheckpoint(sim_, params_);
        ++report_.checkpoints_written;
        last_checkpoint_step_ = sim_.stepCount();
    }
    std::int64_t lastCheckpointStep() const { return last_checkpoint_step_; }
    void setLastCheckpointStep(std::int64_t step) { last_checkpoint_step_ = step; }
    void event(const std::string& kind, const std::string& detail) {
        writer_.appendEvent(sim_.stepCount(), time(), kind, detail);
    }

private:
    double time() const { return static_cast<double>(sim_.stepCount()) * sim_.box().dt(); }

    Simulation& sim_;
    RunFileWriter& writer_;
    const RunParameters& params_;
    const RunHooks& hooks_;
    RunReport& report_;
    std::int64_t last_checkpoint_step_ = -1;
};

/// Runs the loop; a failure is recorded as a stop event on top of the last checkpoint.
void runGuarded(ShearLoop& loop, RunFileWriter& writer, Simulation& sim, std::int64_t target) {
    try {
        try {
            loop.run(target);
        } catch (const NumericalFailure& e) {
            throw NumericalFailure(std::string(e.what()) + "; " + writer.path() +
                                   " keeps the last checkpoint (step " +
                                   std::to_string(loop.lastCheckpointStep()) + ")");
        }
    } catch (const std::exception& e) {
        if (writer.isOpen()) {
            try {
                writer.discardAndRecord(
                    sim.stepCount(), static_cast<double>(sim.stepCount()) * sim.box().dt(),
                    "stopped", "{\"reason\": \"error\", \"message\": " + quoted(e.what()) + "}");
            } catch (const std::exception&) {
                // The original error is the one to report; the committed file is intact either way.
            }
        }
        throw;
    }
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

void warnAboutTimeStep(const Simulation& sim, const RunParameters& params, const RunHooks& hooks,
                       RunReport& report) {
    const ContactTime tc = lightestPairContactTime(sim.particles(), params.contact, params.dt);
    if (tc.steps < 50.0) {
        std::ostringstream m;
        m << "dt = " << params.dt << " is 1/" << tc.steps << " of the contact time " << tc.seconds
          << " of the lightest pair; keep dt below t_c/50 = " << tc.seconds / 50.0;
        report.warnings.push_back(m.str());
        if (hooks.warn) hooks.warn(m.str());
    }
}

void readWindow(RunReport& report, const std::string& path, const RunParameters& params) {
    RunFileReader file(path);
    report.window = windowAverages(file, params.window_start, params.window_end);
}

} // namespace

ContactTime lightestPairContactTime(const Particles& p, const ContactParameters& c, double dt) {
    std::vector<double> m = p.mass;
    std::partial_sort(m.begin(), m.begin() + 2, m.end());
    const double m_red = m[0] * m[1] / (m[0] + m[1]);
    double omega_sq = c.kn / m_red - 0.25 * c.gamma_n * c.gamma_n;
    if (omega_sq <= 0.0) omega_sq = c.kn / m_red; // overdamped: the undamped time bounds it
    ContactTime t;
    t.seconds = std::numbers::pi / std::sqrt(omega_sq);
    t.steps = t.seconds / dt;
    return t;
}

std::vector<WindowAverage> windowAverages(const RunFileReader& file, double from, double to) {
    const std::vector<double> strain = file.observable("strain");
    std::vector<WindowAverage> out;
    for (const std::string& name : observableNames()) {
        if (name == "strain") continue;
        const std::vector<double> v = file.observable(name);
        WindowAverage a{name, 0.0, 0};
        for (std::size_t k = 0; k < v.size() && k < strain.size(); ++k) {
            if (strain[k] < from || strain[k] > to || !std::isfinite(v[k])) continue;
            a.mean += v[k];
            ++a.samples;
        }
        a.mean = a.samples ? a.mean / static_cast<double>(a.samples)
                           : std::numeric_limits<double>::quiet_NaN();
        out.push_back(a);
    }
    return out;
}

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
                    report.window = windowAverages(file, params.window_start, params.window_end);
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
    SimulationSettings settings;
    settings.skin = params.skin;
    settings.profile_bins = params.profile_bins;
    settings.max_overlap_fraction = params.overlap_guard;
    Simulation sim(std::move(init.particles), init.box, params.contact, settings);
    sim.importHistory(init.history);
    report.relaxation_steps = init.relaxation_steps;
    report.relaxed_kinetic_energy = init.relaxed_ke;
    report.kernel = sim.forceField().kernelName();
    warnAboutTimeStep(sim, params, hooks, report);

    RunFileWriter writer(params.out, params, meta, sim);
    writer.appendEvent(
        0, 0.0, "created",
        "{\"scene\": \"/parameters/scene\", \"parameters\": " + quoted(parametersToText(params)) +
            ", \"version\": " + quoted(meta.creator_version) + ", \"build_type\": " +
            quoted(meta.build_type) + ", \"host\": " + quoted(hostName()) + "}");
    if (params.from_lammps.empty()) {
        writer.recordPreparation(init.relaxation_steps, init.relaxed_ke);
        std::ostringstream d;
        d.precision(17);
        d << "{\"relaxation_steps\": " << init.relaxation_steps
          << ", \"kinetic_energy_per_particle\": " << init.relaxed_ke << "}";
        writer.appendEvent(0, 0.0, "prepared", d.str());
    }
    const auto shear_start = Clock::now();
    sim.setup(true);
    ShearLoop loop(sim, writer, params, hooks, report);
    loop.record(true);
    writer.appendEvent(0, 0.0, "shear-started",
                       "{\"shear_rate\": " + formatValue(params.shear_rate) + "}");
    loop.checkpoint();
    writer.commit();
    report.setup_wall_seconds = secondsSince(shear_start);
    runGuarded(loop, writer, sim, params.targetStepFrom(0, 0.0));
    report.wall_seconds = secondsSince(t0);
    readWindow(report, params.out, params);
    return report;
}

RunReport restartRun(const RestartRequest& request, const RunFileMetadata& meta,
                     const RunHooks& hooks) {
    const auto t0 = Clock::now();
    RunReport report;
    Checkpoint cp;
    std::size_t index = 0, count = 0;
    {
        RunFileReader file(request.file);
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
    std::vector<std::string> changes;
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
        changes.push_back("{\"key\": " + quoted(key) + ", \"from\": " + jsonValue(old_value) +
                          ", \"to\": " + jsonValue(new_value) + ", \"affects_trajectory\": " +
                          (rule == ChangeRule::Recorded ? "true" : "false") + "}");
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
        readWindow(report, request.file, params);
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
        writer.emplace(request.out, params, meta, sim);
        writer->appendEvent(cp.step, cp.time, "created",
                            "{\"branched_from\": " + quoted(request.file) +
                                ", \"checkpoint\": " + std::to_string(index) +
                                ", \"parameters\": " + quoted(parametersToText(params)) +
                                ", \"version\": " + quoted(meta.creator_version) +
                                ", \"build_type\": " + quoted(meta.build_type) +
                                ", \"host\": " + quoted(hostName()) + "}");
    } else {
        writer.emplace(RunFileWriter::append(request.file));
    }
    writer->appendEvent(cp.step, cp.time, "restarted",
                        "{\"checkpoint\": " + std::to_string(index) +
                            ", \"step\": " + std::to_string(cp.step) +
                            ", \"version\": " + quoted(meta.creator_version) +
                            ", \"build_type\": " + quoted(meta.build_type) +
                            ", \"host\": " + quoted(hostName()) + "}");
    for (const std::string& c : changes)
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
    readWindow(report, params.out.empty() || !branch ? request.file : request.out, params);
    return report;
}

std::vector<VerifiedSegment> verifyRun(const std::string& path) {
    RunFileReader file(path);
    std::vector<VerifiedSegment> out;
    if (file.checkpointCount() == 0) return out;
    Checkpoint from = file.checkpoint(0);
    for (std::size_t k = 0; k + 1 < file.checkpointCount(); ++k) {
        Checkpoint to = file.checkpoint(k + 1);
        VerifiedSegment seg{k, k + 1, from.step, to.step, false, {}};
        // The segment ran with the parameters and box reference stored at its end.
        LeesEdwardsBox box = to.box;
        box.setStep(from.step);
        Simulation sim = restore(from, to.parameters, box);
        if (!samePhysics(to.parameters, from.parameters)) sim.setup(false);
        sim.advance(to.step - sim.stepCount());
        const Particles& a = sim.particles();
        const Particles& b = to.particles;
        auto compare = [&](const char* name, const std::vector<double>& x,
                           const std::vector<double>& y) {
            if (!seg.difference.empty()) return;
            for (std::size_t i = 0; i < x.size(); ++i)
                if (std::memcmp(&x[i], &y[i], sizeof(double)) != 0) {
                    std::ostringstream m;
                    m.precision(17);
                    m << name << " of particle id " << a.id[i] << ": replay " << x[i] << ", stored "
                      << y[i];
                    seg.difference = m.str();
                    return;
                }
        };
        compare("x", a.x, b.x);
        compare("y", a.y, b.y);
        compare("vx", a.vx, b.vx);
        compare("vy", a.vy, b.vy);
        compare("omega", a.omega, b.omega);
        compare("fx", a.fx, b.fx);
        compare("fy", a.fy, b.fy);
        compare("torque", a.torque, b.torque);
        if (seg.difference.empty()) {
            const std::vector<ContactRecord> h = sim.exportHistory();
            if (h.size() != to.contacts.size()) {
                seg.difference = "contact count: replay " + std::to_string(h.size()) + ", stored " +
                                 std::to_string(to.contacts.size());
            } else {
                for (std::size_t q = 0; q < h.size(); ++q)
                    if (h[q].id_i != to.contacts[q].id_i || h[q].id_j != to.contacts[q].id_j ||
                        std::memcmp(&h[q].sx, &to.contacts[q].sx, sizeof(double)) != 0 ||
                        std::memcmp(&h[q].sy, &to.contacts[q].sy, sizeof(double)) != 0) {
                        seg.difference = "tangential spring of pair (" + std::to_string(h[q].id_i) +
                                         ", " + std::to_string(h[q].id_j) + ")";
                        break;
                    }
            }
        }
        seg.identical = seg.difference.empty();
        if (!seg.identical && !(from.neighbor_list && !from.neighbor_list->sheared_ref_x.empty()))
            seg.difference += " (checkpoint " + std::to_string(k) +
                              " holds no complete neighbour-list record, as in files of schema "
                              "1.0 and 1.1: the replay built a fresh list, which agrees to "
                              "round-off only)";
        out.push_back(seg);
        from = std::move(to);
    }
    return out;
}

} // namespace dem
