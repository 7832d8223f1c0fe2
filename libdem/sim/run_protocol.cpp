#include "libdem/sim/run_protocol.hpp"

#include "libdem/io/lammps_data.hpp"
#include "libdem/prepare/preparation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace dem {
namespace {

bool sameValue(const ParameterValue& a, const ParameterValue& b) {
    if (a.index() != b.index()) return false;
    return a == b;
}

/// A finished run of the same physics that reached at least `target` steps needs no more work.
bool holdsFinishedRun(const std::string& path, const RunParameters& params, std::int64_t target) {
    RunFileReader file(path);
    const auto stored = file.parameters();
    for (const NamedParameter& p : physicsParameters(params)) {
        if (p.name == "steps" || p.name == "strain") continue;
        auto it = stored.find(p.name);
        if (it == stored.end() || !sameValue(it->second, p.value)) return false;
    }
    return file.frameCount() > 0 && file.frameSteps().back() >= target;
}

struct InitialState {
    Particles particles;
    LeesEdwardsBox box;
    std::vector<ContactRecord> history;
    std::int64_t relaxation_steps = 0;
    double relaxed_ke = 0.0;
};

InitialState initialState(const RunParameters& params, const RunHooks& hooks) {
    InitialState s;
    if (!params.from_lammps.empty()) {
        LammpsData d = readLammpsData(params.from_lammps);
        s.particles = std::move(d.particles);
        s.box = LeesEdwardsBox(d.xhi - d.xlo, d.yhi - d.ylo, params.shear_rate, params.dt);
        s.box.setOrigin(d.xlo, d.ylo);
        s.box.setReference(0, d.xy, 0.0);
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
        a.mean = a.samples ? a.mean / static_cast<double>(a.samples) : std::numeric_limits<double>::quiet_NaN();
        out.push_back(a);
    }
    return out;
}

RunReport runProtocol(const RunParameters& params, const RunFileMetadata& meta, bool overwrite,
                      const RunHooks& hooks) {
    params.validate();
    const auto t0 = std::chrono::steady_clock::now();
    RunReport report;
    const std::int64_t target = params.targetSteps();
    if (std::filesystem::exists(params.out)) {
        if (!overwrite) {
            bool finished = false;
            try {
                finished = holdsFinishedRun(params.out, params, target);
            } catch (const std::exception&) {
                finished = false;
            }
            if (!finished)
                throw std::runtime_error(params.out + ": exists and does not hold this run at its target; "
                                         "choose another --out or pass --overwrite");
            RunFileReader file(params.out);
            report.already_complete = true;
            report.steps_done = file.frameSteps().back();
            report.window = windowAverages(file, params.window_start, params.window_end);
            return report;
        }
        std::filesystem::remove(params.out);
    }

    InitialState init = initialState(params, hooks);
    SimulationSettings settings;
    settings.skin = params.skin;
    settings.profile_bins = params.profile_bins;
    Simulation sim(std::move(init.particles), init.box, params.contact, settings);
    sim.importHistory(init.history);
    report.relaxation_steps = init.relaxation_steps;
    report.relaxed_kinetic_energy = init.relaxed_ke;
    report.kernel = sim.forceField().kernelName();

    const ContactTime tc = lightestPairContactTime(sim.particles(), params.contact, params.dt);
    if (tc.steps < 50.0) {
        std::ostringstream m;
        m << "dt = " << params.dt << " is 1/" << tc.steps << " of the contact time " << tc.seconds
          << " of the lightest pair; keep dt below t_c/50 = " << tc.seconds / 50.0;
        report.warnings.push_back(m.str());
        if (hooks.warn) hooks.warn(m.str());
    }

    std::optional<RunFileWriter> file_writer;
    file_writer.emplace(params.out, params, meta, sim);
    RunFileWriter& writer = *file_writer;
    if (params.from_lammps.empty()) writer.recordPreparation(init.relaxation_steps, init.relaxed_ke);
    auto record = [&](bool frame) {
        const std::int64_t step = sim.stepCount();
        writer.appendObservables(step, static_cast<double>(step) * params.dt, sim.observables());
        if (frame) writer.appendFrame(sim, sim.particlePressure());
    };
    const auto shear_start = std::chrono::steady_clock::now();
    sim.setup(true);
    record(true);
    const auto frameDue = [&](std::int64_t step) {
        return step == target || (params.frame_interval > 0 && step % params.frame_interval == 0);
    };
    for (std::int64_t step = 1; step <= target; ++step) {
        const bool frame = frameDue(step);
        const bool sample = frame || step % params.sample_interval == 0;
        sim.step(sample);
        if (sample) {
            if (!std::isfinite(sim.observables().kinetic_energy))
                throw std::runtime_error("non-finite kinetic energy at shear step " + std::to_string(step));
            record(frame);
        }
        if (hooks.progress && (step % 256 == 0 || step == target)) hooks.progress("shear", step, target);
    }
    writer.flush();
    file_writer.reset();
    report.shear_wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - shear_start).count();
    report.steps_done = target;
    report.steps_run = target;
    report.neighbor_builds = sim.neighborList().buildCount();
    report.last = sim.observables();
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    {
        // Read back what was written: the summary comes from the file, as a later reader sees it.
        RunFileReader file(params.out);
        report.window = windowAverages(file, params.window_start, params.window_end);
    }
    return report;
}

} // namespace dem
