#include "libanalysis/stats/block_average.hpp"

#include <cmath>
#include <limits>

namespace dem::analysis {

BlockEstimate blockAverage(const std::vector<double>& series) {
    std::vector<double> x;
    x.reserve(series.size());
    for (double v : series)
        if (std::isfinite(v)) x.push_back(v);
    BlockEstimate e;
    e.samples = x.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (x.empty()) {
        e.mean = e.error = nan;
        return e;
    }
    double sum = 0.0;
    for (double v : x)
        sum += v;
    e.mean = sum / static_cast<double>(x.size());
    if (x.size() < 2) {
        e.error = nan;
        e.blocks = 1;
        return e;
    }
    // Level k: blocks of 2^k samples (a last odd sample of a level is dropped, as in the paper).
    struct Level {
        double error, uncertainty;
        std::size_t blocks, size;
    };
    std::vector<Level> levels;
    std::size_t size = 1;
    while (x.size() >= 2) {
        const std::size_t n = x.size();
        double mean = 0.0;
        for (double v : x)
            mean += v;
        mean /= static_cast<double>(n);
        double ss = 0.0;
        for (double v : x)
            ss += (v - mean) * (v - mean);
        const double err = std::sqrt(ss / (static_cast<double>(n) * static_cast<double>(n - 1)));
        levels.push_back({err, err / std::sqrt(2.0 * static_cast<double>(n - 1)), n, size});
        std::vector<double> halved(n / 2);
        for (std::size_t b = 0; b < n / 2; ++b)
            halved[b] = 0.5 * (x[2 * b] + x[2 * b + 1]);
        x.swap(halved);
        size *= 2;
    }
    // The first level whose next one does not exceed it beyond its uncertainty; only levels with
    // enough blocks count.
    std::size_t chosen = 0;
    bool found = false;
    for (std::size_t k = 0; k + 1 < levels.size() && levels[k + 1].blocks >= kMinBlocks; ++k) {
        chosen = k;
        if (levels[k + 1].error - levels[k].error <= levels[k].uncertainty) {
            found = true;
            break;
        }
        chosen = k + 1;
    }
    e.error = levels[chosen].error;
    e.blocks = levels[chosen].blocks;
    e.block_size = levels[chosen].size;
    e.plateau = found;
    return e;
}

} // namespace dem::analysis
