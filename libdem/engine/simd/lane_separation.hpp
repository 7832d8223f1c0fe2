#pragma once
// LeesEdwardsBox::separation for simd::kLanes pairs at once (the pair kernel's and the neighbour
// list's reach refresh): the same operations lane by lane, hence the same bits, without a branch
// per lane. Sign convention as the box's: r_ij = r_i - r_j (d0), image_vx the x-velocity of j's
// image relative to j (kn = d0 = m0 = 1 units).
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/engine/simd/lanes.hpp"

namespace dem {

class LaneSeparation {
public:
    explicit LaneSeparation(const LeesEdwardsBox& box)
        : lx_(box.lx()), ly_(box.ly()), half_lx_(0.5 * box.lx()), half_ly_(0.5 * box.ly()),
          offset_(box.imageOffset()), image_speed_(box.shearRate() * box.ly()) {}

    /// (dx, dy) = r_i - r_j in, the minimum image out. `Sheared`: the box has an offset or a
    /// shear rate, so an image across the y boundary also shifts x and moves at +-image_speed
    /// (written into image_vx, zero elsewhere; left alone without `Sheared`). Returns whether any
    /// lane's pair reaches across the y boundary: only the blocks along it have such pairs, so
    /// elsewhere the branches are predicted and the images cost nothing.
    template <bool Sheared>
    [[gnu::always_inline]] bool apply(simd::VecD& dx, simd::VecD& dy, simd::VecD& image_vx) const {
        using simd::select;
        const simd::Mask up = dy > half_ly_;
        const simd::Mask down = dy < -half_ly_;
        const bool crosses_y = simd::any(up | down);
        if (crosses_y) {
            dy = select(up, dy - ly_, select(down, dy + ly_, dy));
            if constexpr (Sheared) {
                dx = select(up, dx - offset_, select(down, dx + offset_, dx));
                image_vx = select(up, simd::broadcast(image_speed_),
                                  simd::zeroUnless(down, simd::broadcast(-image_speed_)));
            }
        }
        const simd::Mask right = dx > half_lx_, left = dx < -half_lx_; // at most one fold
        if (simd::any(right | left)) dx = select(right, dx - lx_, select(left, dx + lx_, dx));
        return crosses_y;
    }

private:
    double lx_, ly_, half_lx_, half_ly_, offset_, image_speed_;
};

} // namespace dem
