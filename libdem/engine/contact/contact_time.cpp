#include "libdem/engine/contact/contact_time.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace dem {

ContactTime lightestPairContactTime(const Particles& p, const ContactParameters& c, double dt) {
    std::vector<double> m = p.mass;
    std::partial_sort(m.begin(), m.begin() + 2, m.end());
    const double m_red = m[0] * m[1] / (m[0] + m[1]);
    double omega_sq = c.kn / m_red - 0.25 * c.gamma_n * c.gamma_n;
    if (omega_sq <= 0.0) omega_sq = c.kn / m_red; // overdamped: the undamped time bounds it
    ContactTime t;
    t.seconds = std::numbers::pi / std::sqrt(omega_sq);
    t.steps = t.seconds / dt;
    return t;
}

} // namespace dem
