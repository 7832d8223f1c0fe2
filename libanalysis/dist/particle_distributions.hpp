#pragma once
// The paper's single-particle statistics pooled over the frames of a window (section
// "Real-space organization"): the PDFs of p_i / p_rms and tau_i / tau_rms, normalised in each
// frame by that frame's root mean square over all particles (p_i the per-particle conservative
// pressure, positive in compression; tau_i the torque about +z, counter-clockwise positive), and
// the CDF of |omega_i| / (rate / 2) with its median (rate / 2 is the spin of the affine flow).
#include "libanalysis/frame_pass.hpp"

#include <cstddef>
#include <vector>

namespace dem::analysis {

/// Equal-width bins on [lo, hi), with the values outside counted apart.
struct Histogram {
    double lo = 0.0, hi = 1.0;
    std::vector<double> counts;
    double below = 0.0, above = 0.0, total = 0.0;

    Histogram(double lo_, double hi_, std::size_t bins) : lo(lo_), hi(hi_), counts(bins, 0.0) {}
    void add(double v);
    double width() const { return (hi - lo) / static_cast<double>(counts.size()); }
    /// Probability density of each bin: count / (total * width).
    std::vector<double> density() const;
    /// The fraction of values below each bin's upper edge.
    std::vector<double> cumulative() const;
    /// The value below which `q` of all values lie, linear within a bin (NaN without values, or
    /// when it falls outside [lo, hi)).
    double quantile(double q) const;
};

class ParticleDistributions : public FramePass {
public:
    /// PDF ranges [-kRange, kRange) in units of the rms, kBins bins; the spin CDF on
    /// [0, kSpinRange) in units of rate/2, kSpinBins bins.
    static constexpr double kRange = 6.0;
    static constexpr std::size_t kBins = 120;
    static constexpr double kSpinRange = 20.0;
    static constexpr std::size_t kSpinBins = 2000;

    void prepare(const FrameWindow& window) override;
    void frame(const Frame& frame, double strain) override;
    void conclude() override {}

    const Histogram& pressure() const { return pressure_; }
    const Histogram& torque() const { return torque_; }
    const Histogram& spin() const { return spin_; }
    /// The same for the particles of species 1 (small) or 2 (large) alone, normalised by the rms
    /// over all particles of the frame (so the two together make the whole).
    const Histogram& pressureOfSpecies(int species) const { return by_species_[slot(species)].p; }
    const Histogram& torqueOfSpecies(int species) const { return by_species_[slot(species)].t; }
    const Histogram& spinOfSpecies(int species) const { return by_species_[slot(species)].w; }
    std::size_t frames() const { return frames_; }
    std::size_t particles() const { return particles_; } ///< of each frame

private:
    static std::size_t slot(int species) { return species == 2 ? 1 : 0; }
    struct OfSpecies {
        Histogram p{-kRange, kRange, kBins}, t{-kRange, kRange, kBins},
            w{0.0, kSpinRange, kSpinBins};
    };
    OfSpecies by_species_[2];
    double half_rate_ = 0.0;
    Histogram pressure_{-kRange, kRange, kBins};
    Histogram torque_{-kRange, kRange, kBins};
    Histogram spin_{0.0, kSpinRange, kSpinBins};
    std::size_t frames_ = 0;
    std::size_t particles_ = 0;
};

} // namespace dem::analysis
