#pragma once
// Per-particle pair virial W_i = sum_j r_ij (x) F_ij, split by the force that carries it, filled by
// the pair loop on sample steps only. Global stress (eq. stress) uses (1/2) sum_i W_i because the
// list is full; the particle pressure p_i^(c) uses the conservative parts of W_i alone.
#include "libdem/core/observables.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dem {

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

/// The per-particle virials of the last sample. Entries stay where the sample stored them (the
/// storage order of that step); a renumbering of the particles moves only an index to them, so a
/// list build costs 4 bytes per particle here instead of a copy of all entries into a second table
/// (136 bytes per particle kept, and 1.1 MB moved per build at N = 8192).
class ParticleVirials {
public:
    /// Ready for the sample of n particles that the pair kernel stores next (every entry).
    void beginSample(std::size_t n) {
        if (per_particle_.size() != n) per_particle_.assign(n, VirialAccumulator{});
        entry_of_.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            entry_of_[i] = static_cast<std::uint32_t>(i);
    }
    /// Particle i's sums, in the storage order of the sample step (between beginSample and the
    /// next renumbering, the kernel's).
    void store(std::size_t i, const VirialAccumulator& a) { per_particle_[i] = a; }
    /// Particle i's sums, i in the present storage order.
    const VirialAccumulator& operator[](std::size_t i) const { return per_particle_[entry_of_[i]]; }
    /// Follow a renumbering of the particles: particle k is the old particle old_of[k].
    void renumber(const std::vector<std::uint32_t>& old_of) {
        if (entry_of_.size() != old_of.size()) return; // nothing sampled yet
        renumbered_.resize(old_of.size());             // kept for its capacity
#pragma omp parallel for schedule(static)
        for (std::size_t k = 0; k < old_of.size(); ++k)
            renumbered_[k] = entry_of_[old_of[k]];
        entry_of_.swap(renumbered_);
    }

private:
    std::vector<VirialAccumulator> per_particle_; ///< by storage index at the sample
    std::vector<std::uint32_t> entry_of_;         ///< present storage index -> its entry
    std::vector<std::uint32_t> renumbered_;
};

} // namespace dem
