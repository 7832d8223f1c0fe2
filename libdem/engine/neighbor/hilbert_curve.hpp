#pragma once
// The Hilbert curve through a square grid of cells, for the neighbour list's cell order: cells
// close on the curve are close in space at every scale, so a block of particles finds its
// neighbours' records among those it has just read, also when the system is too large for the
// caches, where an order along rows of cells puts a cell's neighbours above and below a whole row
// of cells away (journal: docs/notes/2026-12-code-comment-figures.md).
#include <cstdint>
#include <utility>

namespace dem {

/// Position of cell (x, y) along the Hilbert curve filling a side x side grid (side a power of
/// two), from 0 at (0, 0). The first half of the curve is the half x < side / 2.
inline std::uint64_t hilbertIndex(std::uint32_t side, std::uint32_t x, std::uint32_t y) {
    std::uint64_t d = 0;
    for (std::uint32_t s = side / 2; s > 0; s /= 2) {
        const std::uint32_t rx = (x & s) ? 1 : 0, ry = (y & s) ? 1 : 0;
        d += std::uint64_t{s} * s * ((3 * rx) ^ ry);
        if (ry == 0) { // turn the quadrant so that the curve runs on through it
            if (rx == 1) {
                x = side - 1 - x;
                y = side - 1 - y;
            }
            std::swap(x, y);
        }
    }
    return d;
}

} // namespace dem
