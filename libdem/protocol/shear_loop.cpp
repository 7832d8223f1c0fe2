#include "libdem/protocol/shear_loop.hpp"

#include "libdem/engine/contact/contact_time.hpp"
#include "libdem/protocol/wall_clock.hpp"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dem {

void ShearLoop::run(std::int64_t target) {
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
        // ones (the same bits): Simulation::step() would run it outside the team of threads,
        // at several times a team step's cost (docs/notes/2026-12-code-comment-figures.md).
        const std::int64_t quiet = step - sim_.stepCount() - (sample ? 1 : 0);
        if (quiet > 0) {
            sim_.advance(quiet);
            report_.steps_run += quiet;
        }
        if (sample) {
            sim_.recordPairs(frame);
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
            event("stopped", Json{{"reason", "signal"}, {"signal", report_.signal}});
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
        event("stopped", Json{{"reason", "done"}});
        writer_.commit(false);
    }
    report_.final_output_seconds += secondsSince(end_of_loop);
    report_.steps_done = sim_.stepCount();
    report_.neighbor_builds = sim_.neighborList().buildCount();
    report_.last = sim_.observables();
}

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
                Json detail{{"reason", "error"}, {"message", std::string(e.what())}};
                fitStringWithin(detail, "message", RunFileWriter::eventDetailBytes());
                writer.discardAndRecord(sim.stepCount(),
                                        static_cast<double>(sim.stepCount()) * sim.box().dt(),
                                        "stopped", detail);
            } catch (const std::exception&) {
                // The original error is the one to report; the committed file is intact either way.
            }
        }
        throw;
    }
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

} // namespace dem
