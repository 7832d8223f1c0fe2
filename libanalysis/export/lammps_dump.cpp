#include "libanalysis/export/lammps_dump.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

namespace dem::analysis {

double lammpsDumpTilt(const Frame& frame) {
    double xy = frame.offset;
    if (xy >= 0.5 * frame.lx)
        xy -= frame.lx;
    else if (xy < -0.5 * frame.lx)
        xy += frame.lx;
    return xy;
}

void writeLammpsDumpFrame(std::FILE* out, const Frame& frame) {
    const Particles& p = frame.particles;
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    const double xy = lammpsDumpTilt(frame);
    const double xlo = frame.xlo, xhi = frame.xlo + frame.lx;
    const double ylo = frame.ylo, yhi = frame.ylo + frame.ly;
    bool ok = std::fprintf(out,
                           "ITEM: TIMESTEP\n%lld\nITEM: NUMBER OF ATOMS\n%zu\n"
                           "ITEM: BOX BOUNDS xy xz yz pp pp pp\n"
                           "%.17g %.17g %.17g\n%.17g %.17g 0\n-0.5 0.5 0\n"
                           "ITEM: ATOMS id type radius x y z vx vy omegaz fx fy tqz pressure\n",
                           static_cast<long long>(frame.step), p.size(), xlo + std::min(0.0, xy),
                           xhi + std::max(0.0, xy), xy, ylo, yhi) > 0;
    for (std::size_t i : order) {
        if (!ok) break;
        ok = std::fprintf(out,
                          "%lld %d %.17g %.17g %.17g 0 %.17g %.17g %.17g %.17g %.17g %.17g "
                          "%.17g\n",
                          static_cast<long long>(p.id[i]), p.type[i], p.radius[i], p.x[i], p.y[i],
                          p.vx[i], p.vy[i], p.omega[i], p.fx[i], p.fy[i], p.torque[i],
                          frame.pressure[i]) > 0;
    }
    if (!ok) throw std::runtime_error("writing the LAMMPS dump failed");
}

} // namespace dem::analysis
