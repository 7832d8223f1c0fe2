#pragma once
// Wall-clock time as the protocol measures it (cadences, the report's timings): a steady clock.
#include <chrono>

namespace dem {

using Clock = std::chrono::steady_clock;

inline double secondsSince(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

} // namespace dem
