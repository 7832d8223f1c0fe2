#pragma once
// Averages of a run's observables over a strain window, read from its run file.
#include "libdem/format/run_file_reader.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace dem::analysis {

struct WindowAverage {
    std::string name;
    double mean = 0.0; ///< NaN without samples
    std::size_t samples = 0;
};

/// The plain mean of each observable (but strain) over the samples whose strain lies in
/// [from, to]; non-finite samples (Omega without shear, C_tau without contacts) are left out.
std::vector<WindowAverage> windowAverages(const RunFileReader& file, double from, double to);

} // namespace dem::analysis
