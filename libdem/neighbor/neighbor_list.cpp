#include "libdem/neighbor/neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dem {

NeighborList::NeighborList(double max_range, double skin, bool keep_history)
    : max_range_(max_range), skin_(skin), keep_history_(keep_history) {
    if (!(max_range > 0.0))
        throw std::invalid_argument("neighbour list: interaction range must be > 0");
    if (!(skin >= 0.0)) throw std::invalid_argument("neighbour list: skin must be >= 0");
}

bool NeighborList::needsRebuild(const Particles& p, const LeesEdwardsBox& box) const {
    if (builds_ == 0 || ref_x_.size() != p.size()) return true;
    double max_sq = 0.0;
#pragma omp parallel for schedule(static) reduction(max : max_sq)
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double dx = p.x[i] - ref_x_[i];
        const double dy = p.y[i] - ref_y_[i];
        max_sq = std::max(max_sq, dx * dx + dy * dy);
    }
    // Pairs across the y boundary also slide by the change of the image offset.
    const double offset_change = std::abs(box.strain() * box.ly() - ref_unwrapped_offset_);
    return 2.0 * std::sqrt(max_sq) + offset_change > skin_;
}

void NeighborList::collectCandidates(const Particles& p, const LeesEdwardsBox& box,
                                     std::vector<std::uint32_t>& row_start,
                                     std::vector<std::uint32_t>& neighbors) const {
    const std::size_t n = p.size();
    const double range = listRange();
    const double range_sq = range * range;
    if (!(range < 0.5 * box.lx() && range < 0.5 * box.ly())) {
        throw std::invalid_argument("neighbour list: box " + std::to_string(box.lx()) + " x " +
                                    std::to_string(box.ly()) +
                                    " is smaller than twice the list range " +
                                    std::to_string(range) + " (interaction range + skin)");
    }
    row_start.assign(n + 1, 0);
    neighbors.clear();
    const int ncx = static_cast<int>(std::floor(box.lx() / range));
    const int ncy = static_cast<int>(std::floor(box.ly() / range));

    auto accept = [&](std::size_t i, std::size_t j, std::vector<std::uint32_t>& row) {
        const Separation s = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
        if (s.dx * s.dx + s.dy * s.dy < range_sq) row.push_back(static_cast<std::uint32_t>(j));
    };

    std::vector<std::uint32_t> row;
    if (ncx < 3 || ncy < 3) {
        // Too few cells for a 3x3 stencil without double counting: all pairs.
        for (std::size_t i = 0; i < n; ++i) {
            row.clear();
            for (std::size_t j = 0; j < n; ++j)
                if (j != i) accept(i, j, row);
            neighbors.insert(neighbors.end(), row.begin(), row.end());
            row_start[i + 1] = static_cast<std::uint32_t>(neighbors.size());
        }
        return;
    }

    const double wx = box.lx() / ncx;
    const double wy = box.ly() / ncy;
    auto cellX = [&](double x) {
        int c = static_cast<int>(std::floor((x - box.xlo()) / wx));
        c %= ncx;
        return c < 0 ? c + ncx : c;
    };
    auto cellY = [&](double y) {
        return std::clamp(static_cast<int>(std::floor((y - box.ylo()) / wy)), 0, ncy - 1);
    };

    // Counting sort of particles into cells; each cell's members stay in ascending index order.
    std::vector<std::uint32_t> cell_start(static_cast<std::size_t>(ncx) * ncy + 1, 0);
    std::vector<int> cell_of(n);
    for (std::size_t i = 0; i < n; ++i) {
        cell_of[i] = cellY(p.y[i]) * ncx + cellX(p.x[i]);
        ++cell_start[cell_of[i] + 1];
    }
    for (std::size_t c = 0; c + 1 < cell_start.size(); ++c)
        cell_start[c + 1] += cell_start[c];
    std::vector<std::uint32_t> members(n);
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        members[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);

    for (std::size_t i = 0; i < n; ++i) {
        row.clear();
        const int cyi = cellY(p.y[i]);
        for (int drow = -1; drow <= 1; ++drow) {
            int cy = cyi + drow;
            double x_center = p.x[i] - box.xlo();
            // The row across the y boundary is the image row, slid by the offset.
            if (cy < 0) {
                cy += ncy;
                x_center += box.offset();
            } else if (cy >= ncy) {
                cy -= ncy;
                x_center -= box.offset();
            }
            const int c0 = static_cast<int>(std::floor((x_center - range) / wx));
            const int c1 = static_cast<int>(std::floor((x_center + range) / wx));
            for (int c = c0; c <= c1; ++c) {
                int cx = c % ncx;
                if (cx < 0) cx += ncx;
                const int cell = cy * ncx + cx;
                for (std::uint32_t k = cell_start[cell]; k < cell_start[cell + 1]; ++k) {
                    const std::uint32_t j = members[k];
                    if (j != i) accept(i, j, row);
                }
            }
        }
        std::sort(row.begin(), row.end());
        row.erase(std::unique(row.begin(), row.end()), row.end());
        neighbors.insert(neighbors.end(), row.begin(), row.end());
        row_start[i + 1] = static_cast<std::uint32_t>(neighbors.size());
    }
}

void NeighborList::build(const Particles& p, const LeesEdwardsBox& box) {
    std::vector<std::uint32_t> new_start;
    std::vector<std::uint32_t> new_neighbors;
    collectCandidates(p, box, new_start, new_neighbors);

    if (keep_history_) {
        TangentialHistory carried;
        carried.sx.assign(new_neighbors.size(), 0.0);
        carried.sy.assign(new_neighbors.size(), 0.0);
        const bool had_list = row_start_.size() == new_start.size();
        if (had_list) {
            for (std::size_t i = 0; i + 1 < new_start.size(); ++i) {
                std::uint32_t a = row_start_[i];
                const std::uint32_t a_end = row_start_[i + 1];
                for (std::uint32_t b = new_start[i]; b < new_start[i + 1]; ++b) {
                    while (a < a_end && neighbors_[a] < new_neighbors[b])
                        ++a;
                    if (a < a_end && neighbors_[a] == new_neighbors[b]) {
                        carried.sx[b] = history_.sx[a];
                        carried.sy[b] = history_.sy[a];
                    }
                }
            }
        }
        history_ = std::move(carried);
    }
    row_start_ = std::move(new_start);
    neighbors_ = std::move(new_neighbors);
    // Rows are sorted and the list is symmetric: the reverse slot is a binary search away.
    partner_.resize(neighbors_.size());
    for (std::size_t i = 0; i + 1 < row_start_.size(); ++i)
        for (std::uint32_t s = row_start_[i]; s < row_start_[i + 1]; ++s) {
            const std::uint32_t j = neighbors_[s];
            const auto first = neighbors_.begin() + row_start_[j],
                       last = neighbors_.begin() + row_start_[j + 1];
            partner_[s] = static_cast<std::uint32_t>(
                std::lower_bound(first, last, static_cast<std::uint32_t>(i)) - neighbors_.begin());
        }
    pair_results_.fx.assign(neighbors_.size(), 0.0);
    pair_results_.fy.assign(neighbors_.size(), 0.0);
    pair_results_.torque.assign(neighbors_.size(), 0.0);
    ref_x_ = p.x;
    ref_y_ = p.y;
    ref_unwrapped_offset_ = box.strain() * box.ly();
    ++builds_;
}

} // namespace dem

namespace dem {

std::vector<ContactRecord> exportHistory(const NeighborList& list, const Particles& p) {
    std::vector<ContactRecord> out;
    if (!list.keepsHistory()) return out;
    const TangentialHistory& h = list.history();
    for (std::size_t i = 0; i < list.particleCount(); ++i) {
        for (std::uint32_t slot = list.rowBegin(i); slot < list.rowEnd(i); ++slot) {
            const std::uint32_t j = list.neighbor(slot);
            if (p.id[j] <= p.id[i]) continue;
            if (h.sx[slot] == 0.0 && h.sy[slot] == 0.0) continue;
            out.push_back({p.id[i], p.id[j], h.sx[slot], h.sy[slot]});
        }
    }
    std::sort(out.begin(), out.end(), [](const ContactRecord& a, const ContactRecord& b) {
        return a.id_i != b.id_i ? a.id_i < b.id_i : a.id_j < b.id_j;
    });
    return out;
}

void importHistory(NeighborList& list, const Particles& p,
                   const std::vector<ContactRecord>& records) {
    if (records.empty()) return;
    if (!list.keepsHistory())
        throw std::runtime_error("contact history given for a scene without friction");
    // Storage order is ascending id order, so an id maps to its index by binary search.
    auto indexOf = [&](std::int64_t id) -> std::size_t {
        auto it = std::lower_bound(p.id.begin(), p.id.end(), id);
        if (it == p.id.end() || *it != id)
            throw std::runtime_error("contact history names unknown particle id " +
                                     std::to_string(id));
        return static_cast<std::size_t>(it - p.id.begin());
    };
    auto slotOf = [&](std::size_t i, std::size_t j) -> std::uint32_t {
        const auto& nb = list.neighbors();
        auto first = nb.begin() + list.rowBegin(i), last = nb.begin() + list.rowEnd(i);
        auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(j));
        if (it == last || *it != j)
            throw std::runtime_error("contact history pair (" + std::to_string(p.id[i]) + ", " +
                                     std::to_string(p.id[j]) +
                                     ") is not within the interaction range");
        return static_cast<std::uint32_t>(it - nb.begin());
    };
    TangentialHistory& h = list.history();
    for (const ContactRecord& r : records) {
        const std::size_t i = indexOf(r.id_i), j = indexOf(r.id_j);
        const std::uint32_t a = slotOf(i, j), b = slotOf(j, i);
        h.sx[a] = r.sx;
        h.sy[a] = r.sy;
        h.sx[b] = -r.sx;
        h.sy[b] = -r.sy;
    }
}

} // namespace dem
