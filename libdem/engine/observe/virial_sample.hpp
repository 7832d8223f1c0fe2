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

/// What the pair kernel applied on each list entry at a sample that records pairs (a frame's
/// pairs): F_c, F_d and F_t (x, y) on i as FramePair has them, and 1 where the pair interacted
/// (r < l_c), 0 elsewhere. Null columns: the sample records no pairs.
struct EntryForceColumns {
    double* conservative = nullptr;
    double* dissipative = nullptr;
    double* tangential_x = nullptr;
    double* tangential_y = nullptr;
    double* interacting = nullptr;
};

/// The per-particle virials of the last sample. Entries stay where the sample stored them (the
/// storage order of that step); a renumbering of the particles moves only an index to them, so a
/// list build costs 4 bytes per particle here instead of a copy of all entries into a second table
/// (136 bytes per particle kept, and 1.1 MB moved per build at N = 8192).
class ParticleVirials {
public:
    /// Ready for the sample of n particles that the pair kernel stores next (every entry), on a
    /// list of `table_size` entries (NeighborList::tableSize()).
    void beginSample(std::size_t n, std::size_t table_size) {
        if (per_particle_.size() != n) per_particle_.assign(n, VirialAccumulator{});
        entry_of_.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            entry_of_[i] = static_cast<std::uint32_t>(i);
        if (record_entries_) {
            for (std::vector<double>* c :
                 {&conservative_, &dissipative_, &tangential_x_, &tangential_y_})
                c->resize(table_size);
            // The kernel writes the entries it reaches; the rest must read as not interacting.
            interacting_.assign(table_size, 0.0);
        }
    }
    /// Whether the samples from now on also record the forces of each list entry.
    void recordEntryForces(bool on) { record_entries_ = on; }
    bool recordsEntryForces() const { return record_entries_; }
    /// The columns the kernel fills (null when no entry forces are recorded); valid, like the
    /// entries they follow, until the next list build.
    EntryForceColumns entryForces() {
        if (!record_entries_) return {};
        return {conservative_.data(), dissipative_.data(), tangential_x_.data(),
                tangential_y_.data(), interacting_.data()};
    }
    const std::vector<double>& interacting() const { return interacting_; }
    const std::vector<double>& conservative() const { return conservative_; }
    const std::vector<double>& dissipative() const { return dissipative_; }
    const std::vector<double>& tangentialX() const { return tangential_x_; }
    const std::vector<double>& tangentialY() const { return tangential_y_; }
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
    bool record_entries_ = false;
    std::vector<double> conservative_, dissipative_, tangential_x_, tangential_y_, interacting_;
};

} // namespace dem
