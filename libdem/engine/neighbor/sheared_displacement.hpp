#pragma once
// The skin criterion's displacements, measured in the frame that shears with the box.
//
// With e the strain since the list was built and A(e) = [[1, e], [0, 1]], a particle's
// sheared-frame position is U = A(-e) r = (x - e y, y) (d0). A Lees-Edwards image of the cell
// above sits at A(e) applied to a fixed lattice there, so the wrap of a particle across any
// boundary shifts U by a constant, and the separation of a pair in any image obeys
//     r_ij(t) - r_ij(build) = A(e) (dU_i - dU_j) + e y_ij(build) e_x,
// dU_i = U_i(t) - U_i(build). Hence |r_ij(t)| >= |r_ij(build)| - (1 + |e|) |dU_i - dU_j|
// - |e| |r_ij(build)|: pairs close in by at most
//     |e| l_list + (1 + |e|) diam,   diam = diagonal of the bounding box of every dU_i
// (l_list the listing range). A flow that follows the shear moves no dU: the list lives as long
// as the non-affine motion allows, whatever the height of the box (the raw displacement of a
// particle at the top grows with rate * Ly / 2, so a criterion on it rebuilds a tall box often).
// The bounding box (not the largest |dU|) makes the bound blind to a drift of the whole system.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace dem {

/// The x component of dU at position (x, y) from the sheared-frame reference `ref_x`, e the strain
/// since the build (doubles or registers of them: every user computes the same bits).
template <class T>
[[gnu::always_inline]] inline T shearedDisplacementX(T x, T y, T ref_x, double e) {
    return (x - e * y) - ref_x;
}

/// Where each particle's displacement is measured from (by storage index): the positions at a
/// reference step (the list's build for the skin criterion, its last reach refresh for the slots
/// the kernel reads), moved with every periodic wrap since. The bound above holds for either, with
/// e the strain since that step.
struct DisplacementReferences {
    double* sheared_x = nullptr; ///< U_x at the reference plus A(-e) of every wrap shift since (d0)
    double* y = nullptr;         ///< y at the reference plus every wrap shift since (d0)
    double* raw_x = nullptr;     ///< x at the reference plus every wrap shift since (d0; for
                                 ///< files; null where not kept)
    double reference_strain = 0.0; ///< the box's strain at the reference step
    /// Moves particle i's references with its periodic wrap (dx, dy) at strain e since the
    /// reference.
    void shift(std::size_t i, double dx, double dy, double e) const {
        sheared_x[i] += dx - e * dy;
        y[i] += dy;
        if (raw_x) raw_x[i] += dx;
    }
};

/// Bounding box of the sheared-frame displacements dU of a set of particles (empty: inverted).
struct DisplacementSpread {
    double lo_x = std::numeric_limits<double>::infinity();
    double hi_x = -std::numeric_limits<double>::infinity();
    double lo_y = std::numeric_limits<double>::infinity();
    double hi_y = -std::numeric_limits<double>::infinity();

    void include(double dux, double duy) {
        lo_x = std::min(lo_x, dux);
        hi_x = std::max(hi_x, dux);
        lo_y = std::min(lo_y, duy);
        hi_y = std::max(hi_y, duy);
    }
    /// Both sets together (order-independent: min and max are exact).
    DisplacementSpread merged(const DisplacementSpread& o) const {
        return {std::min(lo_x, o.lo_x), std::max(hi_x, o.hi_x), std::min(lo_y, o.lo_y),
                std::max(hi_y, o.hi_y)};
    }
    /// The largest |dU_i - dU_j| the box allows (0 when empty).
    double diameter() const {
        if (!(hi_x >= lo_x) || !(hi_y >= lo_y)) return 0.0;
        return std::hypot(hi_x - lo_x, hi_y - lo_y);
    }
};

} // namespace dem
