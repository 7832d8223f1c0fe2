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

/// Particle `from` of src becomes particle `to` of dst, every field.
inline void copyParticle(const Particles& src, std::size_t from, Particles& dst, std::size_t to) {
    dst.id[to] = src.id[from];
    dst.type[to] = src.type[from];
    dst.radius[to] = src.radius[from];
    dst.mass[to] = src.mass[from];
    dst.x[to] = src.x[from];
    dst.y[to] = src.y[from];
    dst.vx[to] = src.vx[from];
    dst.vy[to] = src.vy[from];
    dst.omega[to] = src.omega[from];
    dst.fx[to] = src.fx[from];
    dst.fy[to] = src.fy[from];
    dst.torque[to] = src.torque[from];
}

/// Disk moment of inertia I = m d^2 / 8 = m r^2 / 2 (paper, below eq. eom_rot).
inline double diskInertia(double mass, double radius) {
    return 0.5 * mass * radius * radius;
}

} // namespace dem
