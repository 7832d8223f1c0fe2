// The histogram behind the pooled distributions: bins, the values outside, densities that
// integrate to the fraction inside, cumulative fractions and quantiles, by hand.
#include "libanalysis/dist/particle_distributions.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(UnitHistogram, CountsDensityAndTheValuesOutside) {
    dem::analysis::Histogram h(0.0, 4.0, 4); // bins of width 1
    for (double v : {-1.0, 0.0, 0.5, 1.0, 3.999, 4.0, 7.0})
        h.add(v);
    EXPECT_EQ(h.total, 7.0);
    EXPECT_EQ(h.below, 1.0);
    EXPECT_EQ(h.above, 2.0);
    EXPECT_EQ(h.counts, (std::vector<double>{2.0, 1.0, 0.0, 1.0}));
    const auto d = h.density();
    EXPECT_DOUBLE_EQ(d[0], 2.0 / 7.0);
    double inside = 0.0;
    for (double x : d)
        inside += x * h.width();
    EXPECT_DOUBLE_EQ(inside, 4.0 / 7.0);
    EXPECT_EQ(h.cumulative(), (std::vector<double>{3.0 / 7.0, 4.0 / 7.0, 4.0 / 7.0, 5.0 / 7.0}));
}

TEST(UnitHistogram, QuantilesInterpolateWithinABin) {
    dem::analysis::Histogram h(0.0, 10.0, 10);
    for (double v : {0.5, 1.5, 2.5, 3.5})
        h.add(v);
    EXPECT_DOUBLE_EQ(h.quantile(0.5), 2.0); // two of four values below 2
    EXPECT_DOUBLE_EQ(h.quantile(0.25), 1.0);
    EXPECT_TRUE(std::isnan(dem::analysis::Histogram(0.0, 1.0, 2).quantile(0.5)));
}

} // namespace
