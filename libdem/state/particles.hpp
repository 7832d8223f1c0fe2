#pragma once
// Particle state as structure-of-arrays. Units: d0, m0, sqrt(m0/kn). Storage index order equals
// ascending id order (the loader sorts); the pair kernel visits them in its own (cell) order.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dem {

struct Particles {
    std::vector<std::int64_t> id;
    std::vector<int> type; ///< 1 = small, 2 = large (LAMMPS type numbering)
    std::vector<double> radius;
    std::vector<double> mass;
    std::vector<double> x, y;
    std::vector<double> vx, vy;
    std::vector<double> omega; ///< spin about +z, counter-clockwise positive
    std::vector<double> fx, fy;
    std::vector<double> torque; ///< about +z

    std::size_t size() const { return x.size(); }

    void resize(std::size_t n) {
        id.resize(n);
        type.resize(n);
        radius.resize(n);
        mass.resize(n);
        x.resize(n);
        y.resize(n);
        vx.resize(n);
        vy.resize(n);
        omega.resize(n);
        fx.resize(n);
        fy.resize(n);
        torque.resize(n);
    }
};

/// Disk moment of inertia I = m d^2 / 8 = m r^2 / 2 (paper, below eq. eom_rot).
inline double diskInertia(double mass, double radius) {
    return 0.5 * mass * radius * radius;
}

} // namespace dem
