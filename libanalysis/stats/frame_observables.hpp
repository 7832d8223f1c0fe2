#pragma once
// The sampled observables (core/observables.hpp: the stress of eq. (stress) and its five parts,
// pressure, z, tau_rms, Omega of eq. (omega), C_tau of eq. (ctau), energies, largest overlap)
// recomputed from a stored frame and its pairs (schema 1.5), by the engine's definitions
// (engine/observe/measure.cpp): the same numbers as the in-run sample of the frame's step, to
// round-off (the sums run in another order). Sign convention sigma = -(1/A)[kinetic + virial];
// units kn/d0.
#include "libanalysis/frame_pass.hpp"
#include "libanalysis/stats/window_statistics.hpp"
#include "libdem/core/observables.hpp"

#include <string>
#include <vector>

namespace dem::analysis {

/// The observables of one frame. `profile_bins`: bins of V_x(y) for the kinetic stress (the run's
/// profile-bins; 0: defaultProfileBins). Throws std::invalid_argument for a frame without pairs.
/// A contact is a pair with F_c > 0 (r < d_ij); the shear rate is shear_velocity / ly.
Observables frameObservables(const Frame& frame, double strain, int profile_bins);

/// Every observable series (observableNames()) of the frames of a window, recomputed per frame.
class FrameObservableSeries : public FramePass {
public:
    explicit FrameObservableSeries(int profile_bins) : profile_bins_(profile_bins) {}
    void prepare(const FrameWindow& window) override;
    void frame(const Frame& frame, double strain) override;
    void conclude() override {}

    /// values()[k][t]: series k (in the order of observableNames()) at frame t of the window.
    const std::vector<std::vector<double>>& values() const { return values_; }

private:
    int profile_bins_;
    std::vector<std::vector<double>> values_;
};

/// windowStatistics() with the observables recomputed from the frames of the window instead of
/// read from the in-run samples (`samples` counts frames). Throws std::invalid_argument for a
/// file whose frames have no pairs.
WindowStatistics frameWindowStatistics(const RunFileReader& file, double from, double to,
                                       int profile_bins);

} // namespace dem::analysis
