#pragma once
// The torque-sign correlation resolved by distance along the contact network: for shell k, the
// mean of sgn(tau_i) sgn(tau_j) over the pairs of particles k contact steps apart (the shortest
// path on the contact graph; tau about +z, counter-clockwise positive; sgn(0) = 0). Shell 1, the
// pairs in contact (r < d_ij, i.e. FramePair::normal_conservative > 0), is the paper's C_tau of
// eq. (ctau) exactly as the engine samples it (libdem/engine/observe/measure.cpp: the sign
// products summed over contacts, divided by the number of contacts).
#include "libdem/format/records.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace dem::analysis {

/// The sums of one frame, or pooled over frames: index k = 1..K (index 0 unused).
struct ShellSums {
    std::vector<std::int64_t> sign_sum; ///< sum over the shell's unordered pairs of sgn sgn
    std::vector<std::int64_t> pairs;    ///< the shell's unordered pairs

    explicit ShellSums(std::size_t shells = 0) : sign_sum(shells + 1, 0), pairs(shells + 1, 0) {}
    std::size_t shells() const { return pairs.empty() ? 0 : pairs.size() - 1; }
    /// sign_sum[k] / pairs[k]; NaN for a shell without pairs.
    double correlation(std::size_t k) const;
    void add(const ShellSums& other);
};

/// The shells 1..`shells` of one frame. The graph's edges are the frame's contacts (pairs with
/// normal_conservative > 0), or every stored pair (r < l_c: the attractive shell too) with
/// `attractive_shell`. Breadth-first search from each particle to depth `shells`: the cost is N
/// times the number of particles within `shells` steps. Throws std::invalid_argument without pairs
/// (a file before schema 1.5) or for a pair naming an id the frame does not hold.
ShellSums torqueSignShells(const Frame& frame, std::size_t shells, bool attractive_shell = false);

} // namespace dem::analysis
