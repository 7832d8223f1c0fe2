#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/neighbor/overwrite_buffer.hpp"

#include "libdem/engine/neighbor/hilbert_curve.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <omp.h>

namespace dem {

NeighborList::NeighborList(double max_range, double skin, bool keep_history, double range_factor)
    : max_range_(max_range), skin_(skin), cell_skin_(skin), range_factor_(range_factor),
      keep_history_(keep_history) {
    if (!(max_range > 0.0))
        throw std::invalid_argument("neighbour list: interaction range must be > 0");
    if (!(skin >= 0.0)) throw std::invalid_argument("neighbour list: skin must be >= 0");
}

bool NeighborList::needsRebuild(const Particles& p, const LeesEdwardsBox& box) const {
    if (builds_ == 0 || ref_x_.size() != p.size()) return true;
    const double e = box.strain() - build_strain_;
    DisplacementSpread spread;
    for (std::size_t i = 0; i < p.size(); ++i)
        spread.include(shearedDisplacementX(p.x[i], p.y[i], sheared_ref_x_[i], e),
                       p.y[i] - ref_y_[i]);
    return needsRebuildAfter(spread, box);
}

double NeighborList::approachBound(const DisplacementSpread& spread,
                                   const LeesEdwardsBox& box) const {
    return closingBound(box.strain() - build_strain_, listRange(), spread.diameter());
}

bool NeighborList::needsRebuildAfter(const DisplacementSpread& spread,
                                     const LeesEdwardsBox& box) const {
    return builds_ == 0 || !(approachBound(spread, box) <= skin_);
}

double NeighborList::reachBound(const DisplacementSpread& reach_spread, const LeesEdwardsBox& box,
                                double reference_strain) const {
    return closingBound(box.strain() - reference_strain, listRange() + skin_,
                        reach_spread.diameter());
}

bool NeighborList::advance(const DisplacementSpread& spread, const DisplacementSpread& reach_spread,
                           const LeesEdwardsBox& box) {
    if (needsRebuildAfter(spread, box)) return true;
    approach_ = std::max(approach_, reachBound(reach_spread, box, reach_strain_));
    return false;
}

std::size_t NeighborList::collectRows(const Particles& p, const LeesEdwardsBox& box,
                                      std::vector<CandidateRow>& rows) {
    const std::size_t n = p.size();
    const double range = listRange();
    if (!(range < 0.5 * box.lx() && range < 0.5 * box.ly())) {
        throw std::invalid_argument("neighbour list: box " + std::to_string(box.lx()) + " x " +
                                    std::to_string(box.ly()) +
                                    " is smaller than twice the list range " +
                                    std::to_string(range) + " (interaction range + skin)");
    }
    // Cells sized for the skin the list was made with, whatever this build's: a grid that stays
    // keeps its Hilbert ranks (cached), and the order of a thinner list's cells.
    const double cell_range = std::max(range, max_range_ + cell_skin_);
    const int ncx = static_cast<int>(std::floor(box.lx() / cell_range));
    const int ncy = static_cast<int>(std::floor(box.ly() / cell_range));
    rows.resize(n);

    // Neighbour j of a particle at (xi, yi) of radius radius_i as a candidate, and whether it lies
    // within the pair's listing distance (never beyond the list range, the cell size).
    auto candidate = [&](double xi, double yi, double radius_i, std::uint32_t j, Candidate& out) {
        const Separation s = box.separation(xi, yi, p.x[j], p.y[j]);
        const double rsq = s.dx * s.dx + s.dy * s.dy;
        const double pair_range = pairListRange(radius_i, p.radius[j]);
        out = {std::sqrt(rsq) - (pair_range - skin_), p.id[j], j};
        return rsq < pair_range * pair_range;
    };
    // Closest first relative to the pair's interaction range (r - l_ij: interacting pairs of any
    // sizes come first); ties by id, so the order depends on the positions alone.
    // Returns the row's length.
    auto finish = [](Candidate* first, Candidate* last) {
        std::sort(first, last, [](const Candidate& a, const Candidate& b) {
            return a.gap != b.gap ? a.gap < b.gap : a.id < b.id;
        });
        return static_cast<std::size_t>(
            std::unique(first, last,
                        [](const Candidate& a, const Candidate& b) { return a.j == b.j; }) -
            first);
    };
    // Each thread appends its rows, one after the other, to a pool of its own: written in
    // sequence, not into a small allocation per row scattered over the heap (which made a build
    // inside a run, its caches cold, far slower than the same build repeated warm).
    std::vector<std::vector<Candidate>>& pools = scratch_.row_pools;
    std::vector<std::uint32_t>& row_pool = scratch_.row_pool;
    std::vector<std::size_t>& row_first = scratch_.row_first;
    std::vector<std::uint32_t>& row_length = scratch_.row_length;
    row_pool.resize(n);
    row_first.resize(n);
    row_length.resize(n);
    auto rowsFromPools = [&] { // once the pools no longer grow
        for (std::size_t k = 0; k < n; ++k)
            rows[k] = CandidateRow(pools[row_pool[k]].data() + row_first[k], row_length[k]);
    };

    std::size_t touching_pairs = 0; // entries with gap < 0, each pair counted from both sides
    order_.resize(n);
    if (ncx < 3 || ncy < 3) {
        // Too few cells for a 3x3 stencil without double counting: all pairs, storage order.
        pools.resize(1);
        std::vector<Candidate>& pool = pools[0];
        pool.clear();
        for (std::size_t k = 0; k < n; ++k) {
            order_[k] = static_cast<std::uint32_t>(k);
            const std::size_t start = pool.size();
            for (std::size_t j = 0; j < n; ++j) {
                Candidate c;
                if (j != k &&
                    candidate(p.x[k], p.y[k], p.radius[k], static_cast<std::uint32_t>(j), c))
                    pool.push_back(c);
            }
            pool.resize(start + finish(pool.data() + start, pool.data() + pool.size()));
            row_pool[k] = 0;
            row_first[k] = start;
            row_length[k] = static_cast<std::uint32_t>(pool.size() - start);
            for (std::size_t c = start; c < pool.size(); ++c)
                touching_pairs += pool[c].gap < 0.0;
        }
        rowsFromPools();
        return touching_pairs;
    }

    const double wx = box.lx() / ncx;
    const double wy = box.ly() / ncy;
    // c mod count, for the few periods a cell index is ever off by (no integer division).
    auto wrapCell = [](int c, int count) {
        while (c >= count)
            c -= count;
        while (c < 0)
            c += count;
        return c;
    };
    auto cellX = [&](double x) {
        return wrapCell(static_cast<int>(std::floor((x - box.xlo()) / wx)), ncx);
    };
    auto cellY = [&](double y) {
        return std::clamp(static_cast<int>(std::floor((y - box.ylo()) / wy)), 0, ncy - 1);
    };

    // Counting sort of particles into cells, the cells along a Hilbert curve (each cell in
    // ascending storage index); the sorted members are the kernel order.
    const std::vector<std::uint32_t>& rank = hilbertRanks(ncx, ncy);
    std::vector<std::uint32_t>& cell_start = scratch_.cell_start;
    std::vector<int>& cell_of = scratch_.cell_of;
    std::vector<std::uint32_t>& contacts = scratch_.contacts;
    cell_start.assign(static_cast<std::size_t>(ncx) * ncy + 1, 0);
    cell_of.resize(n);
    contacts.resize(n);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i)
        cell_of[i] = static_cast<int>(rank[cellY(p.y[i]) * ncx + cellX(p.x[i])]);
    for (std::size_t i = 0; i < n; ++i)
        ++cell_start[cell_of[i] + 1];
    for (std::size_t c = 0; c + 1 < cell_start.size(); ++c)
        cell_start[c + 1] += cell_start[c];
    std::vector<std::uint32_t>& fill = scratch_.fill;
    fill.assign(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        order_[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);

#pragma omp parallel
    {
#pragma omp single
        pools.resize(static_cast<std::size_t>(omp_get_num_threads()));
        // (the single's end waits for all: the pools exist)
        const std::uint32_t t = static_cast<std::uint32_t>(omp_get_thread_num());
        // Taken out for the loop: the pools' headers share a cache line, and every append through
        // them moved it between the cores.
        std::vector<Candidate> pool;
        pool.swap(pools[t]);
        pool.clear();
        // Every particle of the stencil is written as a candidate and kept when it lies within
        // its pair's listing distance: no branch to mispredict (about a third are kept).
        std::vector<Candidate> stencil(64);
#pragma omp for schedule(static) reduction(+ : touching_pairs)
        for (std::size_t k = 0; k < n; ++k) {
            const std::uint32_t i = order_[k];
            std::size_t kept = 0;
            const double xi = p.x[i], yi = p.y[i], radius_i = p.radius[i];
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
                    const std::uint32_t cell = rank[cy * ncx + wrapCell(c, ncx)];
                    const std::uint32_t first = cell_start[cell], last = cell_start[cell + 1];
                    if (kept + (last - first) > stencil.size())
                        stencil.resize(2 * (kept + last - first));
                    for (std::uint32_t m = first; m < last; ++m) {
                        const std::uint32_t j = order_[m];
                        kept += (j != i) & candidate(xi, yi, radius_i, j, stencil[kept]);
                    }
                }
            }
            kept = finish(stencil.data(), stencil.data() + kept);
            row_pool[k] = t;
            row_first[k] = pool.size();
            row_length[k] = static_cast<std::uint32_t>(kept);
            pool.insert(pool.end(), stencil.begin(), stencil.begin() + static_cast<long>(kept));
            std::uint32_t touching = 0;
            for (std::size_t c = 0; c < kept; ++c)
                touching += stencil[c].gap < 0.0;
            contacts[k] = touching;
            touching_pairs += touching;
        }
        pools[t].swap(pool); // the rows point into its storage, which the swap keeps
    }
    rowsFromPools();
    sortWindowsByLoad(rows);
    return touching_pairs;
}

const std::vector<std::uint32_t>& NeighborList::hilbertRanks(int ncx, int ncy) {
    if (scratch_.rank_ncx == ncx && scratch_.rank_ncy == ncy) return scratch_.cell_rank;
    std::uint32_t side = 1;
    while (side < static_cast<std::uint32_t>(std::max(ncx, ncy)))
        side *= 2;
    const std::size_t cells = static_cast<std::size_t>(ncx) * ncy;
    std::vector<std::pair<std::uint64_t, std::uint32_t>> along(cells);
    for (int cy = 0; cy < ncy; ++cy)
        for (int cx = 0; cx < ncx; ++cx) {
            const std::uint32_t c = static_cast<std::uint32_t>(cy * ncx + cx);
            // x and y swapped: the first half of the curve is the bottom half of the box, so
            // that two threads meet along the middle and along the sheared boundary, as rows do,
            // and the Lees-Edwards images do not reach across a seam (in the other orientation
            // they do, and two threads ran slower).
            along[c] = {
                hilbertIndex(side, static_cast<std::uint32_t>(cy), static_cast<std::uint32_t>(cx)),
                c};
        }
    std::sort(along.begin(), along.end());
    scratch_.cell_rank.resize(cells);
    for (std::size_t r = 0; r < cells; ++r)
        scratch_.cell_rank[along[r].second] = static_cast<std::uint32_t>(r);
    scratch_.rank_ncx = ncx;
    scratch_.rank_ncy = ncy;
    return scratch_.cell_rank;
}

void NeighborList::sortWindowsByLoad(std::vector<CandidateRow>& rows) {
    // Within windows of consecutive kernel positions (still spatially compact), order particles by
    // their number of contacts, so that the lanes of a block run out of contacts at about the same
    // slot. A function of the positions alone (stable sort of the cell order).
    constexpr std::size_t kWindow = 8 * kLanes;
    const std::size_t n = rows.size();
    const std::vector<std::uint32_t>& contacts = scratch_.contacts;
    std::vector<std::uint32_t>& by_load = scratch_.by_load;
    std::vector<std::uint32_t>& sorted_order = scratch_.sorted_order;
    std::vector<CandidateRow>& sorted_rows = scratch_.sorted_rows;
    by_load.resize(n);
    sorted_order.resize(n);
    sorted_rows.resize(n);
    const std::size_t windows = (n + kWindow - 1) / kWindow;
#pragma omp parallel for schedule(static)
    for (std::size_t w = 0; w < windows; ++w) {
        const std::size_t begin = w * kWindow, end = std::min(n, begin + kWindow);
        for (std::size_t k = begin; k < end; ++k)
            by_load[k] = static_cast<std::uint32_t>(k);
        std::stable_sort(
            by_load.begin() + static_cast<long>(begin), by_load.begin() + static_cast<long>(end),
            [&](std::uint32_t a, std::uint32_t b) { return contacts[a] < contacts[b]; });
        for (std::size_t k = begin; k < end; ++k) {
            sorted_order[k] = order_[by_load[k]];
            sorted_rows[k] = rows[by_load[k]]; // a window's rows stay in the window
        }
    }
    order_.swap(sorted_order);
    rows.swap(sorted_rows);
}

void NeighborList::build(const Particles& p, const LeesEdwardsBox& box, double skin) {
    if (!(skin >= 0.0)) throw std::invalid_argument("neighbour list: skin must be >= 0");
    skin_ = skin;
    order_is_identity_ = false; // a build orders the particles afresh
    const std::size_t n = p.size();
    // Springs of the old list by storage index, only the non-zero ones (the contacts); the
    // buffers are kept for their capacity.
    std::vector<std::uint32_t>& old_first = carried_first_;
    std::vector<CarriedSpring>& old_springs = carried_springs_;
    old_first.clear();
    old_springs.clear();
    const bool carry = keep_history_ && position_.size() == n;
    if (carry) {
        // Counted, placed, then written, each particle's by the thread that reads its row.
        auto carried = [&](std::uint32_t e) {
            return history_.sx[e] != 0.0 || history_.sy[e] != 0.0;
        };
        old_first.assign(n + 1, 0);
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const Row r = row(i);
            std::uint32_t count = 0;
            for (std::uint32_t s = 0; s < r.count; ++s)
                count += carried(r.entry(s));
            old_first[i + 1] = count;
        }
        for (std::size_t i = 0; i < n; ++i)
            old_first[i + 1] += old_first[i];
        resizeForOverwrite(old_springs, old_first[n]);
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < n; ++i) {
            const Row r = row(i);
            std::uint32_t o = old_first[i];
            for (std::uint32_t s = 0; s < r.count; ++s) {
                const std::uint32_t e = r.entry(s);
                if (carried(e)) old_springs[o++] = {neighbor(e), history_.sx[e], history_.sy[e]};
            }
        }
    }

    const std::size_t touching = collectRows(p, box, rows_);
    const std::size_t blocks = (n + kLanes - 1) / kLanes;
    const std::size_t padded = blocks * kLanes;
    position_.resize(n);
    for (std::size_t k = 0; k < n; ++k)
        position_[order_[k]] = static_cast<std::uint32_t>(k);
    order_.resize(padded, order_[n - 1]);
    length_.assign(padded, 0.0);
    block_slots_.assign(blocks, 0);
    block_start_.assign(blocks, 0);
    entry_count_ = 0;
    std::uint32_t total = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        std::size_t longest = 0;
        for (std::size_t k = b * kLanes; k < std::min(n, (b + 1) * kLanes); ++k) {
            longest = std::max(longest, rows_[k].size());
            length_[k] = static_cast<double>(rows_[k].size());
            entry_count_ += rows_[k].size();
        }
        block_slots_[b] = static_cast<std::uint32_t>(longest);
        block_start_[b] = total;
        total += static_cast<std::uint32_t>(longest * kLanes);
    }
    // Sized here, filled below by the thread that owns each block: written once, from the core
    // whose kernel will read them. (Zeroed here by one thread first, they were written twice and
    // the other thread's share crossed cores: two threads filled no faster than one.)
    resizeForOverwrite(slot_neighbor_, total);
    resizeForOverwrite(slot_gap_, total / kLanes);
    resizeForOverwrite(block_span_, blocks);
    if (keep_history_) {
        resizeForOverwrite(history_.sx, total);
        resizeForOverwrite(history_.sy, total);
    }
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t first = block_start_[b], entries = std::size_t{block_slots_[b]} * kLanes;
        std::fill_n(slot_gap_.begin() + static_cast<long>(first / kLanes), block_slots_[b],
                    std::numeric_limits<double>::infinity());
        if (keep_history_) {
            std::fill_n(history_.sx.begin() + static_cast<long>(first), entries, 0.0);
            std::fill_n(history_.sy.begin() + static_cast<long>(first), entries, 0.0);
        }
        Span span{static_cast<std::uint32_t>(b * kLanes),
                  static_cast<std::uint32_t>(b * kLanes + kLanes - 1)};
        for (std::size_t lane = 0; lane < kLanes; ++lane) {
            const std::size_t k = b * kLanes + lane;
            const std::size_t len = k < n ? rows_[k].size() : 0;
            for (std::size_t s = 0; s < block_slots_[b]; ++s) {
                const std::size_t e = block_start_[b] + s * kLanes + lane;
                const std::uint32_t j =
                    s < len ? position_[rows_[k][s].j] : static_cast<std::uint32_t>(k);
                slot_neighbor_[e] = j;
                span.lowest = std::min(span.lowest, j);
                span.highest = std::max(span.highest, j);
            }
            // Lanes of one block are written by one thread: the minimum needs no lock.
            for (std::size_t s = 0; s < len; ++s) {
                double& gap = slot_gap_[block_start_[b] / kLanes + s];
                gap = std::min(gap, rows_[k][s].gap);
            }
            if (!carry || k >= n) continue;
            const std::uint32_t i = order_[k];
            for (std::size_t s = 0; s < len; ++s) {
                const std::uint32_t j = rows_[k][s].j;
                for (std::uint32_t o = old_first[i]; o < old_first[i + 1]; ++o) {
                    if (old_springs[o].j != j) continue;
                    const std::size_t e = block_start_[b] + s * kLanes + lane;
                    history_.sx[e] = old_springs[o].sx;
                    history_.sy[e] = old_springs[o].sy;
                    // The pair touched at the last step and may have parted since: its slot
                    // stays reachable, so the kernel clears the spring when it has.
                    slot_gap_[block_start_[b] / kLanes + s] =
                        -std::numeric_limits<double>::infinity();
                }
            }
        }
        block_span_[b] = span;
    }
    // The next build carries about as many springs as there are contacts now (each counted from
    // both sides): its buffer is ready before the steps that lead to it.
    if (keep_history_) reserveTouched(carried_springs_, touching);
    approach_ = 0.0;
    build_x_ = p.x;
    build_y_ = p.y;
    build_step_ = box.step();
    build_offset_ = box.offset();
    build_strain_ = box.strain();
    ref_x_ = p.x;
    ref_y_ = p.y;
    sheared_ref_x_ = p.x;
    reach_ref_x_ = p.x;
    reach_ref_y_ = p.y;
    reach_strain_ = build_strain_;
    ++builds_;
}

std::vector<std::uint32_t> NeighborList::renumberToKernelOrder() {
    const std::size_t n = position_.size();
    std::vector<std::uint32_t> old_of(order_.begin(), order_.begin() + static_cast<long>(n));
    std::vector<double>& scratch = scratch_.renumbered;
    scratch.resize(n);
    for (std::vector<double>* v :
         {&ref_x_, &ref_y_, &sheared_ref_x_, &build_x_, &build_y_, &reach_ref_x_, &reach_ref_y_}) {
        for (std::size_t k = 0; k < n; ++k)
            scratch[k] = (*v)[old_of[k]];
        v->swap(scratch);
    }
    for (std::size_t k = 0; k < order_.size(); ++k)
        order_[k] = static_cast<std::uint32_t>(std::min(k, n - 1));
    for (std::size_t k = 0; k < n; ++k)
        position_[k] = static_cast<std::uint32_t>(k);
    order_is_identity_ = true;
    return old_of;
}

NeighborList::BuildRecord NeighborList::buildRecord() const {
    return {build_step_, build_offset_, build_strain_,  build_x_, build_y_,
            ref_x_,      ref_y_,        sheared_ref_x_, skin_};
}

void NeighborList::restore(const Particles& p, const LeesEdwardsBox& box,
                           const BuildRecord& record) {
    const std::size_t n = p.size();
    if (record.x.size() != n || record.y.size() != n || record.ref_x.size() != n ||
        record.ref_y.size() != n ||
        (!record.sheared_ref_x.empty() && record.sheared_ref_x.size() != n))
        throw std::invalid_argument("neighbour-list record holds " +
                                    std::to_string(record.x.size()) + " positions for " +
                                    std::to_string(n) + " particles");
    const double skin = record.skin > 0.0 ? record.skin : skin_;
    if (record.sheared_ref_x.empty()) {
        // The skin criterion's references are unknown: a list built now is exact.
        position_.clear();
        build(p, box, skin);
        return;
    }
    Particles at_build = p;
    at_build.x = record.x;
    at_build.y = record.y;
    LeesEdwardsBox box_at_build = box;
    box_at_build.setReference(record.step, record.offset, record.strain);
    box_at_build.setStep(record.step);
    position_.clear(); // no springs to carry: they are imported afterwards
    build(at_build, box_at_build, skin);
    ref_x_ = record.ref_x;
    ref_y_ = record.ref_y;
    sheared_ref_x_ = record.sheared_ref_x;
    reach_ref_x_ = sheared_ref_x_; // the reach counts from the build again
    reach_ref_y_ = ref_y_;
    // How far pairs have closed in since the build is not recorded: assume the most the skin
    // allows (the kernel then visits every slot that may interact; the bits do not change).
    approach_ = skin_;
}

} // namespace dem

namespace dem {

std::vector<ContactRecord> exportHistory(const NeighborList& list, const Particles& p) {
    std::vector<ContactRecord> out;
    if (!list.keepsHistory()) return out;
    const TangentialHistory& h = list.history();
    for (std::size_t i = 0; i < list.particleCount(); ++i) {
        const NeighborList::Row r = list.row(i);
        for (std::uint32_t s = 0; s < r.count; ++s) {
            const std::uint32_t e = r.entry(s);
            const std::uint32_t j = list.neighbor(e);
            if (p.id[j] <= p.id[i]) continue;
            if (h.sx[e] == 0.0 && h.sy[e] == 0.0) continue;
            out.push_back({p.id[i], p.id[j], h.sx[e], h.sy[e]});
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
    // Ids to storage indices (storage need not be in id order).
    std::vector<std::pair<std::int64_t, std::size_t>> by_id(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        by_id[i] = {p.id[i], i};
    std::sort(by_id.begin(), by_id.end());
    auto indexOf = [&](std::int64_t id) -> std::size_t {
        auto it = std::lower_bound(by_id.begin(), by_id.end(), std::pair{id, std::size_t{0}});
        if (it == by_id.end() || it->first != id)
            throw std::runtime_error("contact history names unknown particle id " +
                                     std::to_string(id));
        return it->second;
    };
    auto entryOf = [&](std::size_t i, std::size_t j) -> std::uint32_t {
        const NeighborList::Row r = list.row(i);
        for (std::uint32_t s = 0; s < r.count; ++s)
            if (list.neighbor(r.entry(s)) == j) return r.entry(s);
        throw std::runtime_error("contact history pair (" + std::to_string(p.id[i]) + ", " +
                                 std::to_string(p.id[j]) + ") is not within the interaction range");
    };
    TangentialHistory& h = list.history();
    for (const ContactRecord& r : records) {
        const std::size_t i = indexOf(r.id_i), j = indexOf(r.id_j);
        const std::uint32_t a = entryOf(i, j), b = entryOf(j, i);
        h.sx[a] = r.sx;
        h.sy[a] = r.sy;
        h.sx[b] = -r.sx;
        h.sy[b] = -r.sy;
    }
}

} // namespace dem
