#include "libanalysis/export/frame_table.hpp"

#include <algorithm>
#include <limits>
#include <numeric>
#include <vector>

namespace dem::analysis {

void writeFrameCsv(std::ostream& out, const Frame& frame) {
    const Particles& p = frame.particles;
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    out.precision(std::numeric_limits<double>::max_digits10);
    out << "id,type,diameter,x,y,vx,vy,omega,fx,fy,torque,pressure\n";
    for (std::size_t i : order) {
        out << p.id[i] << ',' << p.type[i] << ',' << 2.0 * p.radius[i] << ',' << p.x[i] << ','
            << p.y[i] << ',' << p.vx[i] << ',' << p.vy[i] << ',' << p.omega[i] << ',' << p.fx[i]
            << ',' << p.fy[i] << ',' << p.torque[i] << ',' << frame.pressure[i] << '\n';
    }
}

} // namespace dem::analysis
