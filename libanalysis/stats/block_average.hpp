#pragma once
// The mean of a correlated time series and its standard error by blocking (Flyvbjerg & Petersen,
// J. Chem. Phys. 91, 461 (1989)): the series is halved into blocks of 2, 4, 8, ... samples; the
// naive error of the block means grows with the block size while the blocks are correlated and
// levels off once they are not. The estimate is taken at the first level where it stops growing
// beyond its own uncertainty, sigma_k / sqrt(2 (n_k - 1)); `plateau` is false when no level with
// at least kMinBlocks blocks reached one (the error is then a lower bound).
#include <cstddef>
#include <vector>

namespace dem::analysis {

struct BlockEstimate {
    double mean = 0.0;
    double error = 0.0;         ///< standard error of the mean (NaN for fewer than 2 samples)
    std::size_t samples = 0;    ///< finite samples used
    std::size_t blocks = 0;     ///< independent blocks at the chosen level
    std::size_t block_size = 1; ///< samples per block there
    bool plateau = false;       ///< the blocking estimate levelled off
};

/// Fewest blocks a level may have to be used.
inline constexpr std::size_t kMinBlocks = 8;

/// The estimate for `series` in time order. Non-finite values are left out (Omega without shear,
/// C_tau without contacts).
BlockEstimate blockAverage(const std::vector<double>& series);

} // namespace dem::analysis
