#pragma once
// Full Verlet list (each pair stored from both sides) built from a Lees-Edwards-aware cell list.
// Each particle's neighbours are sorted by storage index, so force sums run in a canonical order
// that does not depend on when the list was built: a restarted run and an uninterrupted one sum
// the same terms in the same order. The tangential history lives beside the list entries and is
// carried across rebuilds by a merge of the two sorted neighbour rows.
#include "libdem/box/lees_edwards_box.hpp"
#include "libdem/state/particles.hpp"

#include <cstdint>
#include <vector>

namespace dem {

/// Tangential spring of a contact as a lab-frame vector (LAMMPS gran/hooke/history convention).
struct TangentialHistory {
    std::vector<double> sx, sy; ///< one entry per list slot; zero while the pair is not touching
};

class NeighborList {
public:
    /// `max_range`: the largest interaction distance of any pair (l_c of the largest pair);
    /// `skin`: extra shell, the list stays valid until pairs close in by `skin`.
    NeighborList(double max_range, double skin, bool keep_history);

    /// True when a particle may have entered the interaction range since the last build:
    /// twice the largest displacement plus the Lees-Edwards offset change exceeds the skin.
    bool needsRebuild(const Particles& p, const LeesEdwardsBox& box) const;

    /// Rebuild from the current positions; histories of pairs present in both lists are kept.
    void build(const Particles& p, const LeesEdwardsBox& box);

    /// Move a particle's build reference along with a periodic wrap of the particle.
    void shiftReference(std::size_t i, double dx, double dy) {
        ref_x_[i] += dx;
        ref_y_[i] += dy;
    }

    std::size_t particleCount() const { return row_start_.empty() ? 0 : row_start_.size() - 1; }
    std::uint32_t rowBegin(std::size_t i) const { return row_start_[i]; }
    std::uint32_t rowEnd(std::size_t i) const { return row_start_[i + 1]; }
    std::uint32_t neighbor(std::uint32_t slot) const { return neighbors_[slot]; }
    std::size_t entryCount() const { return neighbors_.size(); }
    const std::vector<std::uint32_t>& rowStarts() const { return row_start_; }
    const std::vector<std::uint32_t>& neighbors() const { return neighbors_; }

    bool keepsHistory() const { return keep_history_; }
    TangentialHistory& history() { return history_; }
    /// The slot of the reverse pair: partner(slot of (i, j)) is the slot of (j, i).
    const std::vector<std::uint32_t>& partners() const { return partner_; }
    /// Per-slot results of the last once-per-pair evaluation (force on the row's particle and its
    /// torque decrement), summed by each particle over its row; sized with the list.
    struct PairResults {
        std::vector<double> fx, fy, torque;
    };
    PairResults& pairResults() { return pair_results_; }
    const TangentialHistory& history() const { return history_; }

    std::int64_t buildCount() const { return builds_; }
    double listRange() const { return max_range_ + skin_; }
    double skin() const { return skin_; }

private:
    void collectCandidates(const Particles& p, const LeesEdwardsBox& box,
                           std::vector<std::uint32_t>& row_start,
                           std::vector<std::uint32_t>& neighbors) const;

    double max_range_;
    double skin_;
    bool keep_history_;
    std::vector<std::uint32_t> row_start_;
    std::vector<std::uint32_t> neighbors_;
    TangentialHistory history_;
    std::vector<std::uint32_t> partner_;
    PairResults pair_results_;
    std::vector<double> ref_x_, ref_y_;
    double ref_unwrapped_offset_ = 0.0; ///< rate * Ly * t at the last build
    std::int64_t builds_ = 0;
};

} // namespace dem

namespace dem {

/// One contact's tangential spring keyed by particle ids (id_i < id_j), as stored in files.
struct ContactRecord {
    std::int64_t id_i;
    std::int64_t id_j;
    double sx; ///< spring of the (i, j) evaluation; the (j, i) one is its exact negation
    double sy;
};

/// Non-zero springs of the list, one record per pair, ordered by (id_i, id_j).
std::vector<ContactRecord> exportHistory(const NeighborList& list, const Particles& p);

/// Put springs back into a freshly built list; a record whose pair is not in the list (or whose
/// ids are unknown) throws std::runtime_error naming the pair.
void importHistory(NeighborList& list, const Particles& p,
                   const std::vector<ContactRecord>& records);

} // namespace dem
