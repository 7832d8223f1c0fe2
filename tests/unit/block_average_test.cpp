// The blocking estimate of a correlated mean's standard error (Flyvbjerg & Petersen): a hand case,
// independent samples, and an AR(1) series whose error is known in closed form.
#include "libanalysis/stats/block_average.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace {

TEST(UnitBlockAverage, AHandCaseTooShortForBlocking) {
    // 4 samples: only the first level has enough data; mean 2.5, sample variance 5/3.
    const auto e = dem::analysis::blockAverage({1.0, 2.0, 3.0, 4.0});
    EXPECT_DOUBLE_EQ(e.mean, 2.5);
    EXPECT_DOUBLE_EQ(e.error, std::sqrt((5.0 / 3.0) / 4.0));
    EXPECT_EQ(e.samples, 4u);
    EXPECT_EQ(e.blocks, 4u);
    EXPECT_EQ(e.block_size, 1u);
    EXPECT_FALSE(e.plateau);
}

TEST(UnitBlockAverage, NonFiniteSamplesAreLeftOut) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const auto e = dem::analysis::blockAverage({1.0, nan, 3.0});
    EXPECT_EQ(e.samples, 2u);
    EXPECT_DOUBLE_EQ(e.mean, 2.0);
    EXPECT_TRUE(std::isnan(dem::analysis::blockAverage({nan}).mean));
}

// Independent unit-variance samples: the error is 1/sqrt(n), found at the first level.
TEST(UnitBlockAverage, IndependentSamplesGiveTheNaiveError) {
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<double> x(1 << 14);
    for (double& v : x)
        v = normal(rng);
    const auto e = dem::analysis::blockAverage(x);
    EXPECT_TRUE(e.plateau);
    EXPECT_NEAR(e.error * std::sqrt(static_cast<double>(x.size())), 1.0, 0.1);
}

// AR(1), x_t = a x_(t-1) + u_t with unit innovations: the mean's error is
// sqrt(var_x (1 + a) / (1 - a) / n), var_x = 1 / (1 - a^2); here 4.4 times the naive error, which
// an estimate taken at the first level (or without blocking) would report.
TEST(UnitBlockAverage, CorrelatedSamplesGiveTheirTrueError) {
    const double a = 0.9;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<double> x(1 << 17);
    double v = 0.0;
    for (double& s : x)
        s = v = a * v + normal(rng);
    const double n = static_cast<double>(x.size());
    const double exact = std::sqrt(1.0 / (1.0 - a * a) * (1.0 + a) / (1.0 - a) / n);
    const auto e = dem::analysis::blockAverage(x);
    EXPECT_TRUE(e.plateau);
    EXPECT_NEAR(e.error / exact, 1.0, 0.15);
    EXPECT_GT(e.block_size, 8u);
    EXPECT_GE(e.blocks, dem::analysis::kMinBlocks);
}

} // namespace
