#pragma once
// The distribution of contact forces pooled over the frames of a window, from each frame's pairs
// (schema 1.5): the PDFs of the normal force F_n / <F_n> and of the tangential force
// |F_t| / <F_n> (each frame by its own mean normal force over its contacts), the mobilisation
// |F_t| / (mu |F_n|), and the fraction of contacts at the Coulomb limit of eq. (ft). A contact is
// a pair with F_c > 0 (r < d_ij); F_n = F_c + F_d along n_ij, repulsive positive (eqs. fc, fd);
// pairs of the attractive shell carry no tangential force and are counted apart. Units: kn d0.
#include "libanalysis/dist/particle_distributions.hpp"
#include "libanalysis/frame_pass.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace dem::analysis {

class ContactDistributions : public FramePass {
public:
    /// Normal force on [kNormalLo, kNormalHi) in kNormalBins bins, tangential on [0,
    /// kTangentialHi), mobilisation on [0, kMobilisationHi), in units of the frame's <F_n>.
    static constexpr double kNormalLo = -2.0, kNormalHi = 10.0;
    static constexpr std::size_t kNormalBins = 240;
    static constexpr double kTangentialHi = 6.0;
    static constexpr std::size_t kTangentialBins = 120;
    static constexpr double kMobilisationHi = 1.05;
    static constexpr std::size_t kMobilisationBins = 105;
    /// A contact is at the Coulomb limit when |F_t| >= (1 - kCoulombTolerance) mu |F_n|: the
    /// kernel's truncation puts it there to rounding (a few ulps), far inside this margin.
    static constexpr double kCoulombTolerance = 1e-6;
    /// Pair types by species, small (1) and large (2): 1-1, 1-2, 2-2.
    static constexpr std::size_t kPairTypes = 3;

    /// `mu`: the friction coefficient of the run (0: no friction, no mobilisation or fraction).
    explicit ContactDistributions(double mu) : mu_(mu) {}
    void prepare(const FrameWindow& window) override;
    /// Throws std::invalid_argument for a frame without pairs.
    void frame(const Frame& frame, double strain) override;
    void conclude() override {}

    const Histogram& normal() const { return normal_; }
    const Histogram& tangential() const { return tangential_; }
    const Histogram& mobilisation() const { return mobilisation_; }
    /// The normal-force PDF of each pair type (by the frame's <F_n> over all contacts).
    const Histogram& normalByPairType(std::size_t type) const { return normal_by_type_[type]; }
    /// Per frame: the fraction of its contacts at the Coulomb limit (NaN without contacts).
    const std::vector<double>& coulombFractions() const { return coulomb_fraction_; }
    /// Per frame: its contacts, and its pairs in the attractive shell.
    const std::vector<double>& contacts() const { return contacts_; }
    const std::vector<double>& shellPairs() const { return shell_; }
    double mu() const { return mu_; }

private:
    double mu_;
    Histogram normal_{kNormalLo, kNormalHi, kNormalBins};
    Histogram tangential_{0.0, kTangentialHi, kTangentialBins};
    Histogram mobilisation_{0.0, kMobilisationHi, kMobilisationBins};
    std::array<Histogram, kPairTypes> normal_by_type_{Histogram{kNormalLo, kNormalHi, kNormalBins},
                                                      Histogram{kNormalLo, kNormalHi, kNormalBins},
                                                      Histogram{kNormalLo, kNormalHi, kNormalBins}};
    std::vector<double> coulomb_fraction_, contacts_, shell_;
};

} // namespace dem::analysis
