// The reach refresh (NeighborList::refreshReach): the slot gaps the kernel's skip reads, measured
// again from the positions of a step, so that the slots it reads follow the displacements since
// then instead of those since the build. Units d0; a gap is r - l_ij, negative for a pair that
// interacts.
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/simd/lane_separation.hpp"

#include <limits>

namespace dem {

void NeighborList::refreshReach(const simd::ParticleRecord* records, const LeesEdwardsBox& box,
                                std::size_t block_begin, std::size_t block_end, double approach) {
    using simd::VecD;
    constexpr int W = kLanes;
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const LaneSeparation images(box);
    const std::size_t n = position_.size();
    for (std::size_t b = block_begin; b < block_end; ++b) {
        double* gap = slot_gap_.data() + block_start_[b] / W;
        // The slots the kernel read at this step: measured. The others held no pair closer than
        // `approach` beyond its range at the last refresh, nor a spring, and can have closed in by
        // `approach` since.
        const std::uint32_t reach = reachableSlots(b, approach);
        for (std::uint32_t s = reach; s < block_slots_[b]; ++s)
            gap[s] -= approach;
        std::uint32_t own[W];
        for (int l = 0; l < W; ++l)
            own[l] = static_cast<std::uint32_t>(b * W + l);
        const simd::RecordLanes I = simd::loadTransposed(records, own);
        const VecD row_length = simd::load(length_.data() + b * W);
        for (std::uint32_t s = 0; s < reach; ++s) {
            const std::size_t e = block_start_[b] + std::size_t{s} * W;
            // A spring stays until the kernel sees its pair apart: the slot stays reachable.
            if (keep_history_ && simd::anyBitSet(simd::load(history_.sx.data() + e),
                                                 simd::load(history_.sy.data() + e))) {
                gap[s] = -kInf;
                continue;
            }
            const simd::RecordLanes J = simd::loadTransposed(records, slot_neighbor_.data() + e);
            VecD dx = I.x - J.x, dy = I.y - J.y, image_vx{};
            images.apply<true>(dx, dy, image_vx);
            const VecD range = range_factor_ > 0.0 ? range_factor_ * (I.radius + J.radius)
                                                   : simd::broadcast(max_range_);
            const simd::Mask valid = static_cast<double>(s) < row_length;
            const VecD lane_gap =
                simd::select(valid, simd::sqrt(dx * dx + dy * dy) - range, simd::broadcast(kInf));
            double smallest = kInf;
            for (int l = 0; l < W; ++l)
                smallest = std::min(smallest, lane_gap[l]);
            gap[s] = smallest;
        }
        for (int l = 0; l < W; ++l) {
            const std::size_t k = b * W + l;
            if (k >= n) break;
            const std::uint32_t i = order_[k];
            reach_ref_x_[i] = records[k].x; // U = x at the reference step itself
            reach_ref_y_[i] = records[k].y;
        }
    }
}

} // namespace dem
