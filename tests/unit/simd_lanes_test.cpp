// The lane helpers the pair kernel relies on for exact bits (simd/lanes.hpp).
#include "libdem/engine/simd/lanes.hpp"

#include <gtest/gtest.h>

namespace {

// Guards anyBitSet, which decides whether a slot's springs must be zeroed: every lane of both
// vectors counts, and -0.0 (a sign bit alone) is a bit set.
TEST(UnitSimdLanes, AnyBitSetSeesEveryLaneOfBothVectorsAndNegativeZero) {
    using dem::simd::VecD;
    EXPECT_FALSE(dem::simd::anyBitSet(VecD{}, VecD{}));
    for (int which = 0; which < 2; ++which)
        for (int lane = 0; lane < dem::simd::kLanes; ++lane) {
            alignas(64) double a[dem::simd::kLanes] = {}, b[dem::simd::kLanes] = {};
            (which == 0 ? a : b)[lane] = -0.0;
            EXPECT_TRUE(dem::simd::anyBitSet(dem::simd::load(a), dem::simd::load(b)))
                << (which == 0 ? "first" : "second") << " vector, lane " << lane;
        }
}

} // namespace
