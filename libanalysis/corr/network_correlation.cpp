#include "libanalysis/corr/network_correlation.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace dem::analysis {
namespace {

int sign(double v) {
    return (v > 0.0) - (v < 0.0);
}

} // namespace

double ShellSums::correlation(std::size_t k) const {
    if (k >= pairs.size() || pairs[k] == 0) return std::numeric_limits<double>::quiet_NaN();
    return static_cast<double>(sign_sum[k]) / static_cast<double>(pairs[k]);
}

void ShellSums::add(const ShellSums& other) {
    if (sign_sum.size() < other.sign_sum.size()) {
        sign_sum.resize(other.sign_sum.size(), 0);
        pairs.resize(other.pairs.size(), 0);
    }
    for (std::size_t k = 0; k < other.pairs.size(); ++k) {
        sign_sum[k] += other.sign_sum[k];
        pairs[k] += other.pairs[k];
    }
}

ShellSums torqueSignShells(const Frame& frame, std::size_t shells, bool attractive_shell) {
    if (!frame.pairs) throw std::invalid_argument("the file has no contact pairs (schema < 1.5)");
    const Particles& p = frame.particles;
    const std::size_t n = p.size();
    // Particles are in ascending id order: an id's index by binary search.
    auto indexOf = [&](std::int64_t id) {
        const auto it = std::lower_bound(p.id.begin(), p.id.end(), id);
        if (it == p.id.end() || *it != id)
            throw std::invalid_argument("frame at step " + std::to_string(frame.step) +
                                        ": a pair names particle id " + std::to_string(id) +
                                        ", which the frame does not hold");
        return static_cast<std::size_t>(it - p.id.begin());
    };
    // The graph in compressed rows: degree counts, then the neighbours.
    std::vector<std::size_t> start(n + 1, 0);
    std::vector<std::pair<std::size_t, std::size_t>> edges;
    edges.reserve(frame.pairs->size());
    for (const FramePair& q : *frame.pairs) {
        if (!attractive_shell && !(q.normal_conservative > 0.0)) continue;
        const std::size_t i = indexOf(q.id_i), j = indexOf(q.id_j);
        if (i == j) continue;
        edges.emplace_back(i, j);
        ++start[i + 1];
        ++start[j + 1];
    }
    for (std::size_t i = 0; i < n; ++i)
        start[i + 1] += start[i];
    std::vector<std::size_t> adjacent(start[n]), fill(start.begin(), start.end() - 1);
    for (const auto& [i, j] : edges) {
        adjacent[fill[i]++] = j;
        adjacent[fill[j]++] = i;
    }

    ShellSums sums(shells);
    std::vector<int> sgn(n);
    for (std::size_t i = 0; i < n; ++i)
        sgn[i] = sign(p.torque[i]);
    // One search from every particle; each unordered pair is counted from its lower index. A
    // duplicated edge in the input cannot count a pair twice: a particle is visited once.
    constexpr std::size_t kUnseen = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> depth(n, kUnseen), visited;
    for (std::size_t source = 0; source < n; ++source) {
        visited.assign(1, source);
        depth[source] = 0;
        for (std::size_t head = 0; head < visited.size(); ++head) {
            const std::size_t u = visited[head];
            if (depth[u] == shells) continue;
            for (std::size_t e = start[u]; e < start[u + 1]; ++e) {
                const std::size_t v = adjacent[e];
                if (depth[v] != kUnseen) continue;
                depth[v] = depth[u] + 1;
                visited.push_back(v);
                if (v > source) {
                    sums.sign_sum[depth[v]] += sgn[source] * sgn[v];
                    ++sums.pairs[depth[v]];
                }
            }
        }
        for (const std::size_t v : visited)
            depth[v] = kUnseen;
    }
    return sums;
}

} // namespace dem::analysis
