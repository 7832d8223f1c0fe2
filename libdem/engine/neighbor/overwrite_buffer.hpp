#pragma once
// Tables that a neighbour-list build writes from scratch (slot entries, springs, gaps, damping
// coefficients, the springs it carries over) are sized through this.
//
// Why not plain resize(): a sheared run's lists lengthen as the shear sets in, so each of the
// first builds grew its tables by a little. Every growth reallocated, copied the old contents that
// the build then overwrote, and touched fresh pages, whose faults cost the first builds inside a
// run more than their own work. A table that must grow is allocated anew, empty, with an eighth
// more than it needs, so that the growths that follow fit (journal:
// docs/notes/2026-12-code-comment-figures.md).
#include <cstddef>
#include <vector>

namespace dem {

/// v.size() becomes n; the contents are unspecified (the caller writes every element).
template <class T> void resizeForOverwrite(std::vector<T>& v, std::size_t n) {
    if (n > v.capacity()) {
        std::vector<T>().swap(v); // nothing to copy
        v.reserve(n + n / 8);
    }
    v.resize(n);
}

/// Capacity for at least n elements, with the pages behind them touched now; the size is kept.
/// For a buffer that a later build fills (the springs it carries over), so that the first page
/// faults happen where the buffer is sized (at set-up), not inside the steps.
template <class T> void reserveTouched(std::vector<T>& v, std::size_t n) {
    if (n <= v.capacity()) return;
    const std::size_t size = v.size();
    std::vector<T> grown;
    grown.reserve(n + n / 8);
    grown.assign(v.begin(), v.end());
    grown.resize(grown.capacity()); // value-initialised: written, so resident
    grown.resize(size);
    v.swap(grown);
}

} // namespace dem
