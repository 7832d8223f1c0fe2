// The sizing helpers for tables a list build rewrites: growth happens at once with headroom and
// without copying, and a buffer sized ahead keeps its contents and its size.
#include "libdem/engine/neighbor/overwrite_buffer.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace dem {
namespace {

TEST(UnitOverwriteBuffer, GrowsWithAnEighthOfHeadroomAndStaysPutWithinIt) {
    std::vector<double> table;
    resizeForOverwrite(table, 800);
    EXPECT_EQ(table.size(), 800u);
    EXPECT_GE(table.capacity(), 900u);
    const double* storage = table.data();
    // A later build that needs a little more (a list lengthening under shear) reuses the storage.
    resizeForOverwrite(table, 880);
    EXPECT_EQ(table.size(), 880u);
    EXPECT_EQ(table.data(), storage);
    resizeForOverwrite(table, 100); // shrinking keeps the capacity too
    EXPECT_EQ(table.data(), storage);
    EXPECT_EQ(table.size(), 100u);
}

TEST(UnitOverwriteBuffer, ReserveTouchedKeepsSizeAndContents) {
    std::vector<int> carried{4, 5, 6};
    reserveTouched(carried, 1000);
    EXPECT_EQ(carried, (std::vector<int>{4, 5, 6}));
    EXPECT_GE(carried.capacity(), 1000u);
    const int* storage = carried.data();
    carried.resize(1000); // a later fill within the capacity does not reallocate
    EXPECT_EQ(carried.data(), storage);
    reserveTouched(carried, 10); // already enough: nothing changes
    EXPECT_EQ(carried.data(), storage);
    EXPECT_EQ(carried.size(), 1000u);
}

} // namespace
} // namespace dem
