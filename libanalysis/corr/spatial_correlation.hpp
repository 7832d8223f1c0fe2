#pragma once
// The spatial autocorrelation of a per-particle field over the frames of a strain window, on a
// grid in the sheared frame of the Lees-Edwards cell (grid_correlation.hpp), and optionally the
// torque-sign correlation by distance along the contact network (network_correlation.hpp).
//
// Definitions. Per frame, the field's fluctuation df_i = f_i - <f>_frame (the frame's mean over
// its particles, per component; the raw f_i with keep_mean) is deposited at the nearest grid
// point. With S_ff(D), S_nn(D) the grid pair sums (ordered pairs, i = j included) and the self
// terms removed at D = 0 (sum_i |df_i|^2 and N),
//     C(D) = [sum_frames S_ff(D)] / [sum_frames S_nn(D)] / <|df|^2>,
// the mean of df_i . df_j over the pairs i != j at grid displacement D, divided by the mean of
// |df_i|^2 over every particle of every frame: C = 1 for perfectly correlated neighbours, 0 for
// none. A vector field (the non-affine velocity) has df_i . df_j = sum of the components'
// products. C(r) pools the same sums over the grid displacements whose real length (this frame's
// offset: grid_correlation.hpp) lies in [k dr, (k + 1) dr), for r < min(Lx, Ly) / 2: the
// pair-weighted mean of df_i . df_j at real distance r. Since the offset changes from frame to
// frame, the sums are binned by real displacement in every frame, never accumulated in the sheared
// frame.
//
// Fields (C itself has no unit): spin omega_i [sqrt(kn/m0)] and torque tau_i [kn d0^2], both about
// +z, counter-clockwise positive; pressure p_i^(c) [kn], positive in compression;
// nonaffine-velocity dv_i = (vx_i - rate (y_i - y_mid), vy_i) with rate = shear_velocity / Ly and
// y_mid = ylo + Ly / 2, the affine profile of the Lees-Edwards drive with zero mean (the
// boundary conserves momentum; the run starts at rest).
#include "libanalysis/corr/grid_correlation.hpp"
#include "libanalysis/corr/network_correlation.hpp"
#include "libanalysis/frame_pass.hpp"

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dem::analysis {

enum class CorrelationField { Spin, Torque, Pressure, NonaffineVelocity };
/// "spin", "torque", "pressure", "nonaffine-velocity", in the order of the enum.
const std::vector<std::string>& correlationFieldNames();
std::optional<CorrelationField> correlationFieldNamed(const std::string& name);
const std::string& nameOf(CorrelationField field);

/// The field's values of a frame, one vector per component (1, or 2 for the non-affine velocity),
/// in particle order; raw (the mean not yet removed).
std::vector<std::vector<double>> fieldValues(const Frame& frame, CorrelationField field);

/// The grid pair sums of one frame (index b Mx + a of the grid displacement, ordered pairs, i = j
/// included): S_ff of the given components and S_nn. S_nn is rounded to the integer it is (FFT
/// round-off aside), and S_ff set to 0 where S_nn is 0 (no pair: the sum is exactly empty).
struct GridPairSums {
    std::vector<double> ff, nn;
};
GridPairSums gridPairSums(const Frame& frame, const std::vector<std::vector<double>>& values,
                          GridAutocorrelation& fft);

struct CorrelationOptions {
    CorrelationField field = CorrelationField::Spin;
    double cell = 0.5;      ///< largest grid spacing [d0]
    double dr = 0.0;        ///< radial bin width [d0]; 0: the cell
    bool keep_mean = false; ///< correlate f_i itself, not f_i - <f>_frame
    bool map = false;       ///< also the 2D map C(dx, dy)
    /// Network shells 1..shells of the torque sign (0: none), from the frames that hold pairs
    /// (schema 1.5); with require_pairs a frame without pairs is an error.
    std::size_t shells = 0;
    bool require_pairs = false;
    bool attractive_shell = false; ///< the network's edges: every stored pair (r < l_c)
};

class SpatialCorrelation : public FramePass {
public:
    explicit SpatialCorrelation(const CorrelationOptions& options);
    ~SpatialCorrelation() override;

    void prepare(const FrameWindow& window) override;
    /// Throws std::invalid_argument for a frame whose box differs from the first frame's, a
    /// position outside the primary cell, missing pressures, or (with require_pairs) no pairs.
    void frame(const Frame& frame, double strain) override;
    void conclude() override {}

    const CorrelationOptions& options() const { return options_; }
    std::size_t frames() const { return frames_; }
    std::size_t particles() const { return particles_; } ///< of the last frame
    const ShearedGrid& grid() const { return grid_; }
    double dr() const { return dr_; }
    std::vector<double> binCentres() const;
    /// Pooled over frames, by radial bin: sum of df_i . df_j and the number of ordered pairs
    /// i != j (each unordered pair twice).
    const std::vector<double>& pairSum() const { return pair_sum_; }
    const std::vector<double>& pairCount() const { return pair_count_; }
    /// <|df_i|^2> over every particle of every frame.
    double meanSquare() const;
    /// C(r) by bin; NaN for a bin without pairs or a field without variance.
    std::vector<double> correlation() const;
    /// The first r at which C falls below 1/e, linear between the points (0, 1) (the self term:
    /// C = 1 at r = 0 by definition) and (bin centre, C) of the bins with pairs; NaN if it
    /// never does within the range.
    double correlationLength() const;

    /// The map, with `map`: rows dy = db hy, db = -floor(My/2) .. ceil(My/2) - 1, columns
    /// dx = da hx, da = -floor(Mx/2) .. ceil(Mx/2) - 1; each frame's row db is shifted by its
    /// real shift o db hy / Ly rounded to whole cells, so a cell's dx is the real dx within hx / 2.
    /// Row-major (db slow), NaN without pairs.
    std::vector<double> mapCorrelation() const;
    const std::vector<double>& mapCount() const { return map_count_; }

    /// With shells: the pooled sums, and the mean over frames of each frame's shell value (the
    /// mean the in-run samples of C_tau give over the same frames).
    const ShellSums& shellSums() const { return shell_sums_; }
    std::vector<double> shellFrameMean() const;
    std::size_t shellFrames() const { return shell_frames_; } ///< the frames that held pairs

private:
    CorrelationOptions options_;
    ShearedGrid grid_;
    std::unique_ptr<GridAutocorrelation> fft_;
    double dr_ = 0.0;
    std::size_t frames_ = 0, particles_ = 0, shell_frames_ = 0;
    double xlo_ = 0.0, ylo_ = 0.0;
    double square_sum_ = 0.0, values_ = 0.0;
    std::vector<double> pair_sum_, pair_count_;
    std::vector<double> map_sum_, map_count_;
    ShellSums shell_sums_;
    std::vector<double> shell_frame_sum_, shell_frame_count_;
};

} // namespace dem::analysis
