#pragma once
// The statistics of a run's observables over a strain window: each observable's mean over the
// in-run samples whose strain lies in the window, with its standard error by blocking
// (block_average.hpp). Read from the run file, one series at a time.
#include "libanalysis/stats/block_average.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace dem::analysis {

struct ObservableStatistic {
    std::string name;
    BlockEstimate estimate;
};

struct WindowStatistics {
    double from = 0.0, to = 0.0;                  ///< the window asked for [strain]
    std::size_t samples = 0;                      ///< samples whose strain lies in it
    double first = 0.0, last = 0.0;               ///< strain of the first and last of them
    double run_first = 0.0, run_last = 0.0;       ///< strain range of all the file's samples
    std::vector<ObservableStatistic> observables; ///< every series but strain, in file order
};

/// The window statistics of `file`; a window holding no sample gives samples = 0 (and NaN means).
WindowStatistics windowStatistics(const RunFileReader& file, double from, double to);

} // namespace dem::analysis
