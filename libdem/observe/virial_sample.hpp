#pragma once
// Per-particle pair virial W_i = sum_j r_ij (x) F_ij, split by the force that carries it, filled by
// the pair loop on sample steps only. Global stress (eq. stress) uses (1/2) sum_i W_i because the
// list is full; the particle pressure p_i^(c) uses the conservative parts of W_i alone.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dem {

enum class VirialPart : int { Repulsive = 0, Attractive = 1, Dissipative = 2, Tangential = 3 };
inline constexpr int kVirialPartCount = 4;
inline constexpr std::array<const char*, kVirialPartCount> kVirialPartNames = {
    "repulsive", "attractive", "dissipative", "tangential"};

/// xx, yy, xy and yx components of r_ij,alpha F_ij,beta for each part, and the contact count;
/// `Real` is double per particle, or a vector of lanes inside the pair kernel.
template <class Real, class Count> struct VirialSums {
    std::array<Real, kVirialPartCount> xx{}, yy{}, xy{}, yx{};
    Count contacts{}; ///< overlapping pairs r < d_ij

    void add(VirialPart part, Real dx, Real dy, Real fx, Real fy) {
        const int k = static_cast<int>(part);
        xx[k] += dx * fx;
        yy[k] += dy * fy;
        xy[k] += dx * fy;
        yx[k] += dy * fx;
    }
};
using VirialAccumulator = VirialSums<double, int>;

class ParticleVirials {
public:
    void resize(std::size_t n) {
        per_particle_.assign(n, VirialAccumulator{});
        // Sized with the sample, not at the first renumbering: that comes with a list build
        // inside the steps, where its first touch of the pages cost two threads 4 ms at N = 8192.
        renumbered_.assign(n, VirialAccumulator{});
    }
    std::size_t size() const { return per_particle_.size(); }
    void store(std::size_t i, const VirialAccumulator& a) { per_particle_[i] = a; }
    const VirialAccumulator& operator[](std::size_t i) const { return per_particle_[i]; }
    /// Follow a renumbering of the particles: entry k becomes the old entry old_of[k].
    void renumber(const std::vector<std::uint32_t>& old_of) {
        if (per_particle_.size() != old_of.size()) return; // nothing sampled yet
        renumbered_.resize(old_of.size());                 // kept for its capacity
#pragma omp parallel for schedule(static)
        for (std::size_t k = 0; k < old_of.size(); ++k)
            renumbered_[k] = per_particle_[old_of[k]];
        per_particle_.swap(renumbered_);
    }

private:
    std::vector<VirialAccumulator> per_particle_;
    std::vector<VirialAccumulator> renumbered_;
};

} // namespace dem
