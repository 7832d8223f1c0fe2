#pragma once
// Full Verlet list (each pair stored from both sides) built from a Lees-Edwards-aware cell list,
// laid out for the SIMD pair kernel:
//  - kernel order: particles are visited in cell order (the cells along a Hilbert curve whose
//    first half is the bottom half of the box), so blocks of kLanes consecutive particles are
//    spatial neighbours whatever the storage (id) order, and so are the particles a block reads;
//  - slot-major rows: entry (block b, slot s, lane l) is the s-th neighbour of the block's l-th
//    particle, so one slot of a block is kLanes consecutive indices and kLanes springs;
//  - each row is sorted closest first relative to the pair's interaction range (r - l_ij at
//    build time; ties by id), so the interacting pairs fill the first slots, a slot where no lane
//    interacts is skipped, and slots too far at the build to have closed in are not read at all.
// Each particle sums its forces in its row order, which is a function of the positions at the last
// build alone: the result is bitwise independent of the thread count and of the storage order, and
// a run rebuilt from the same positions (a restart at a checkpoint, where the protocol rebuilds)
// sums the same terms in the same order. The tangential springs live beside the entries and are
// carried across rebuilds by matching pairs.
#include "libdem/core/contact_record.hpp"
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/core/neighbor_list_record.hpp"
#include "libdem/core/particles.hpp"
#include "libdem/engine/neighbor/sheared_displacement.hpp"
#include "libdem/engine/simd/lanes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace dem {

/// Tangential spring of a contact as a lab-frame vector (LAMMPS gran/hooke/history convention).
struct TangentialHistory {
    std::vector<double> sx, sy; ///< one entry per list entry; zero while the pair is not touching
};

class NeighborList {
public:
    static constexpr int kLanes = simd::kLanes;

    /// `max_range`: the largest interaction distance of any pair (l_c of the largest pair);
    /// `skin`: extra shell, the list stays valid until pairs close in by `skin`.
    /// `range_factor` > 0: pair (i, j) interacts up to range_factor * (r_i + r_j) and is listed
    /// within that plus the skin (as LAMMPS's per-type cutoffs); 0: every pair up to max_range.
    NeighborList(double max_range, double skin, bool keep_history, double range_factor = 0.0);

    /// True when a pair may have closed in by more than the skin since the last build (the bound
    /// of sheared_displacement.hpp on the sheared-frame displacements from the references).
    bool needsRebuild(const Particles& p, const LeesEdwardsBox& box) const;

    /// The same criterion, given the spread of the displacements (which the integrator's drift
    /// pass measures on its way).
    bool needsRebuildAfter(const DisplacementSpread& spread, const LeesEdwardsBox& box) const;
    /// needsRebuildAfter, and when the list stays, remember how far pairs may have closed in since
    /// the last reach refresh (`reach_spread`: the displacements from reachReferences(); for
    /// reachableSlots).
    bool advance(const DisplacementSpread& spread, const DisplacementSpread& reach_spread,
                 const LeesEdwardsBox& box);
    /// How far two particles may have closed in since the build, given the spread of the
    /// sheared-frame displacements: |e| listRange() + (1 + |e|) spread.diameter(), e the strain
    /// since the build.
    double approachBound(const DisplacementSpread& spread, const LeesEdwardsBox& box) const;
    /// The same since a reach refresh at strain `reference_strain`, from the displacements since
    /// it: listed pairs were at most listRange() + skin apart then (the skin bounds how far they
    /// moved apart since the build), hence |e| (listRange() + skin) + (1 + |e|) diameter.
    double reachBound(const DisplacementSpread& reach_spread, const LeesEdwardsBox& box,
                      double reference_strain) const;
    /// The largest reach bound since the last reach refresh (or the build): what reachableSlots
    /// takes.
    double approach() const { return approach_; }
    /// The strain of the last reach refresh (or the build).
    double reachStrain() const { return reach_strain_; }
    /// advance()'s memory, for a team of threads that ran steps on its own copy of it (and may
    /// have refreshed the reach, at `reference_strain`, on the way).
    void recordReach(double approach, double reference_strain) {
        approach_ = approach;
        reach_strain_ = reference_strain;
    }
    /// The reach refresh of blocks [block_begin, block_end): each slot's gap becomes the smallest
    /// gap r - l_ij of its lanes now (`records`: the kernel's records of this step, kernel order),
    /// -infinity where a lane holds a spring, and, for a slot not reachable at `approach` (the
    /// reach bound of this step), its last gap less `approach`, a lower bound of it now; the
    /// blocks' particles' reach references become their positions now. Afterwards the reach
    /// bound counts from this step: call recordReach(0, box.strain()) (a team: for its copy).
    /// The rows keep their order, so the sums do not change: only which slots are read does.
    void refreshReach(const simd::ParticleRecord* records, const LeesEdwardsBox& box,
                      std::size_t block_begin, std::size_t block_end, double approach);
    /// false: reachableSlots is every slot (a reference that must give the same bits).
    void setSkipUnreachableSlots(bool skip) { skip_unreachable_ = skip; }
    /// Leading slots of block b that may hold an interacting pair now: a pair whose separation
    /// at the build (or the last reach refresh) exceeded its interaction range by more than the
    /// largest approach since cannot interact (the minimum-image distance changes by at most the
    /// sum of the two displacements and the offset change). The block's later slots are skipped
    /// unread: they hold no interaction and no spring, so skipping them changes no bit. `approach`:
    /// approach() (or a team's copy of it).
    [[gnu::always_inline]] std::uint32_t reachableSlots(std::size_t b, double approach) const {
        if (!skip_unreachable_) return block_slots_[b];
        const double reach = approach + 1e-9 * (1.0 + skin_); // far above rounding
        const double* gap = slot_gap_.data() + block_start_[b] / kLanes;
        std::uint32_t s = block_slots_[b];
        while (s > 0 && gap[s - 1] >= reach)
            --s;
        return s;
    }
    /// Displacement references by storage index, for that pass to read and move with wraps.
    DisplacementReferences references() {
        return {sheared_ref_x_.data(), ref_y_.data(), ref_x_.data(), build_strain_};
    }
    /// The reach references (positions at the last reach refresh, or the build), likewise.
    DisplacementReferences reachReferences() {
        return {reach_ref_x_.data(), reach_ref_y_.data(), nullptr, reach_strain_};
    }

    /// Rebuild from the current positions; histories of pairs present in both lists are kept.
    void build(const Particles& p, const LeesEdwardsBox& box) { build(p, box, skin_); }
    /// The same with another skin, which the new list keeps until its own rebuild (SkinPolicy).
    void build(const Particles& p, const LeesEdwardsBox& box, double skin);

    /// Renumber the caller's storage to the kernel order of the last build: afterwards particle k
    /// of the storage must be the one at kernel position k (kernelOrder() becomes the identity).
    /// Returns the permutation to apply, new index -> old index. The springs stay where they are.
    std::vector<std::uint32_t> renumberToKernelOrder();

    /// The list as plain values (core/neighbor_list_record.hpp): stored in checkpoints, so a
    /// restart rebuilds the very list (and summation order) the interrupted run was using.
    using BuildRecord = NeighborListRecord;
    BuildRecord buildRecord() const;
    /// Rebuild the list a BuildRecord describes (springs start at zero: import them after); one
    /// without sheared-frame references gets a list built from the current positions instead.
    /// Throws std::invalid_argument when the record does not fit the particles.
    void restore(const Particles& p, const LeesEdwardsBox& box, const BuildRecord& record);

    // --- Row access by storage index (observables, files, tests) ---------------------------------
    /// Entries of particle i's row: first + s * kLanes for s < count, in row order.
    struct Row {
        std::uint32_t first;
        std::uint32_t count;
        std::uint32_t entry(std::uint32_t s) const { return first + s * kLanes; }
    };
    Row row(std::size_t i) const {
        const std::uint32_t k = position_[i];
        return {block_start_[k / kLanes] + k % kLanes, static_cast<std::uint32_t>(length_[k])};
    }
    /// row(i) without the slots that cannot hold an interacting pair now (reachableSlots).
    Row interactingRow(std::size_t i) const {
        Row r = row(i);
        r.count = std::min(r.count, reachableSlots(position_[i] / kLanes, approach_));
        return r;
    }
    /// Storage index of the neighbour held by an entry.
    std::uint32_t neighbor(std::uint32_t entry) const { return order_[slot_neighbor_[entry]]; }
    std::size_t particleCount() const { return position_.size(); }
    /// Number of (i, j) entries, both directions counted.
    std::size_t entryCount() const { return entry_count_; }

    // --- Kernel layout
    // ----------------------------------------------------------------------------
    /// Storage index of the particle at each kernel position; padded to whole blocks by repeating
    /// the last particle (padding lanes have empty rows).
    const std::vector<std::uint32_t>& kernelOrder() const { return order_; }
    /// Kernel position k holds storage index k (after renumberToKernelOrder(), until the next
    /// build): the kernel may then store a block's forces as whole registers.
    bool kernelOrderIsIdentity() const { return order_is_identity_; }
    std::size_t blockCount() const { return block_slots_.size(); }
    std::uint32_t blockSlots(std::size_t b) const { return block_slots_[b]; }
    std::uint32_t blockStart(std::size_t b) const { return block_start_[b]; }
    /// Entries of the slot-major table, padding included (the size of per-entry arrays).
    std::size_t tableSize() const { return slot_neighbor_.size(); }
    /// Kernel position of each entry's neighbour (padding entries hold the lane's own position).
    const std::uint32_t* slotNeighbors() const { return slot_neighbor_.data(); }
    /// Points entry `e` at kernel position `to` (a thread's own copy of a record beyond the
    /// kernel positions, see RecordHalo) and returns where it pointed. Only the pair kernel may
    /// read the list until every such entry is pointed back.
    std::uint32_t redirectEntry(std::uint32_t e, std::uint32_t to) {
        return std::exchange(slot_neighbor_[e], to);
    }
    /// The lowest and the highest kernel position that block b's entries name at the build, its
    /// own positions included: a block whose span lies inside a range of positions reads nothing
    /// outside it (what lets a team's halo skip most blocks when it lists its imports).
    struct Span {
        std::uint32_t lowest, highest;
    };
    Span blockNeighborSpan(std::size_t b) const { return block_span_[b]; }
    /// Row length at each kernel position, as doubles for lane comparisons.
    const double* rowLengths() const { return length_.data(); }

    bool keepsHistory() const { return keep_history_; }
    TangentialHistory& history() { return history_; }
    const TangentialHistory& history() const { return history_; }

    std::int64_t buildCount() const { return builds_; }
    /// The largest listing distance (cell size): max_range + skin.
    double listRange() const { return max_range_ + skin_; }
    /// Listing distance of a pair of radii r_i, r_j.
    double pairListRange(double radius_i, double radius_j) const {
        return range_factor_ > 0.0 ? range_factor_ * (radius_i + radius_j) + skin_ : listRange();
    }
    /// The skin of the present list (it may differ from one build to the next: SkinPolicy).
    double skin() const { return skin_; }
    /// The step of the present list's build.
    std::int64_t buildStep() const { return build_step_; }

private:
    /// sheared_displacement.hpp's bound on how far two particles closed in since a reference
    /// step: |e| separation + (1 + |e|) diameter, e the strain since it, `separation` the largest
    /// separation of a listed pair then, `diameter` that of the displacements' bounding box.
    static double closingBound(double strain, double separation, double diameter) {
        const double e = std::abs(strain);
        return e * separation + (1.0 + e) * diameter;
    }
    struct Candidate {
        double gap; ///< r - l_ij: separation beyond the pair's interaction range
        std::int64_t id;
        std::uint32_t j;
    };
    /// One particle's candidates, closest first, in a pool of the build scratch.
    using CandidateRow = std::span<Candidate>;
    /// Returns the number of row entries that touch (gap < 0): each contact counted from both
    /// sides.
    std::size_t collectRows(const Particles& p, const LeesEdwardsBox& box,
                            std::vector<CandidateRow>& rows);
    /// The cells of an ncx x ncy grid ranked along a Hilbert curve (cached for the grid).
    const std::vector<std::uint32_t>& hilbertRanks(int ncx, int ncy);
    /// Within windows of kernel positions, order particles by contact count (see collectRows).
    void sortWindowsByLoad(std::vector<CandidateRow>& rows);

    double max_range_;
    double skin_;
    double cell_skin_; ///< the skin given at construction, which sizes the cells
    double range_factor_;
    bool keep_history_;
    bool order_is_identity_ = false;      ///< kernelOrderIsIdentity()
    std::vector<std::uint32_t> order_;    ///< kernel position -> storage index (padded)
    std::vector<std::uint32_t> position_; ///< storage index -> kernel position
    std::vector<std::uint32_t> block_slots_, block_start_;
    std::vector<std::uint32_t> slot_neighbor_;
    std::vector<Span> block_span_; ///< per block, see blockNeighborSpan
    std::vector<double> length_;
    /// Per block and slot: smallest gap of its lanes at the build, or a lower bound of it at the
    /// last reach refresh (refreshReach).
    std::vector<double> slot_gap_;
    double approach_ = 0.0;     ///< largest reach bound since the last reach refresh (or the build)
    double reach_strain_ = 0.0; ///< the box's strain at it
    std::vector<double> reach_ref_x_, reach_ref_y_; ///< see reachReferences
    bool skip_unreachable_ = true;
    std::size_t entry_count_ = 0;
    std::vector<CandidateRow> rows_; ///< build scratch: each particle's row, in scratch_'s pools
    /// More build scratch, kept for its capacity (a build allocates nothing once warm).
    struct BuildScratch {
        std::vector<std::uint32_t> cell_start, fill, by_load, contacts, sorted_order;
        std::vector<int> cell_of;
        std::vector<CandidateRow> sorted_rows;
        /// The rows themselves, each thread's one after the other in a pool of its own: row k
        /// is row_length[k] candidates from row_first[k] of pool row_pool[k].
        std::vector<std::vector<Candidate>> row_pools;
        std::vector<std::uint32_t> row_pool, row_length;
        std::vector<std::size_t> row_first;
        std::vector<double> renumbered;
        std::vector<std::uint32_t> cell_rank; ///< cell (row-major) -> position along the curve
        int rank_ncx = 0, rank_ncy = 0;       ///< the grid cell_rank is for
    };
    BuildScratch scratch_;
    struct CarriedSpring {
        std::uint32_t j;
        double sx, sy;
    };
    /// Build scratch: the old list's springs by storage index (kept for their capacity).
    std::vector<std::uint32_t> carried_first_;
    std::vector<CarriedSpring> carried_springs_;
    TangentialHistory history_;
    std::vector<double> build_x_, build_y_;
    std::int64_t build_step_ = 0;
    double build_offset_ = 0.0, build_strain_ = 0.0;
    std::vector<double> ref_x_, ref_y_, sheared_ref_x_; ///< see DisplacementReferences
    std::int64_t builds_ = 0;
};

} // namespace dem

namespace dem {

/// Non-zero springs of the list, one record per pair, ordered by (id_i, id_j).
std::vector<ContactRecord> exportHistory(const NeighborList& list, const Particles& p);

/// Put springs back into a freshly built list; a record whose pair is not in the list (or whose
/// ids are unknown) throws std::runtime_error naming the pair.
void importHistory(NeighborList& list, const Particles& p,
                   const std::vector<ContactRecord>& records);

} // namespace dem
