#pragma once
// The shear steps of one invocation: steps to a target with samples, frames and checkpoints
// written to the run file at their cadences, answering a stop signal with a checkpoint. Steps that
// need nothing but stepping run together (Simulation::advance).
#include "libdem/core/run_parameters.hpp"
#include "libdem/engine/sim/simulation.hpp"
#include "libdem/format/run_file_writer.hpp"
#include "libdem/protocol/run_protocol.hpp"
#include "libdem/protocol/state_exchange.hpp"

#include <cmath>
#include <cstdint>

namespace dem {

/// The shear steps of one invocation, from the simulation's current step to `target`.
class ShearLoop {
public:
    ShearLoop(Simulation& sim, RunFileWriter& writer, const RunParameters& params,
              const RunHooks& hooks, RunReport& report)
        : sim_(sim), writer_(writer), params_(params), hooks_(hooks), report_(report) {}

    /// Steps to `target`, then the final checkpoint and the "stopped" event, committed; or, on a
    /// stop signal, a checkpoint and the "stopped" event at the next step boundary.
    void run(std::int64_t target);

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
        return step == target ||
               (params_.frame_interval > 0 && step % params_.frame_interval == 0) ||
               isWindowFrameStep(step);
    }
    /// frame-strain: inside [window-start, window-end], the first step of the window and the
    /// first step at or past each multiple of frame-strain (strains as the box computes them).
    bool isWindowFrameStep(std::int64_t step) const {
        if (params_.frame_strain <= 0.0) return false;
        LeesEdwardsBox probe = sim_.box();
        probe.setStep(step);
        const double now = probe.strain();
        if (now < params_.window_start || now > params_.window_end) return false;
        probe.setStep(step - 1);
        const double before = probe.strain();
        return before < params_.window_start ||
               std::floor(now / params_.frame_strain) != std::floor(before / params_.frame_strain);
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
        if (frame) writer_.appendFrame(frameOf(sim_));
    }
    void checkpoint() {
        writer_.appendCheckpoint(checkpointOf(sim_, params_));
        ++report_.checkpoints_written;
        last_checkpoint_step_ = sim_.stepCount();
    }
    std::int64_t lastCheckpointStep() const { return last_checkpoint_step_; }
    void setLastCheckpointStep(std::int64_t step) { last_checkpoint_step_ = step; }
    void event(const std::string& kind, const Json& detail) {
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

/// Runs the loop; a failure is recorded as a stop event on top of the last checkpoint (the error
/// message cut to fit the event table, if it must be) and rethrown.
void runGuarded(ShearLoop& loop, RunFileWriter& writer, Simulation& sim, std::int64_t target);

/// Warns (through the hooks, and in the report) when dt exceeds 1/50 of the lightest pair's
/// contact time.
void warnAboutTimeStep(const Simulation& sim, const RunParameters& params, const RunHooks& hooks,
                       RunReport& report);

} // namespace dem
