#pragma once
// The duration of a binary collision under the linear spring-dashpot law (paper eqs. fc, fd):
// t_c = pi / sqrt(kn/m_red - gamma_n^2/4), in sqrt(m0/kn); what the time step is judged against.
#include "libdem/core/model_parameters.hpp"
#include "libdem/core/particles.hpp"

namespace dem {

struct ContactTime {
    double seconds = 0.0; ///< duration of a binary collision of the lightest pair [sqrt(m0/kn)]
    double steps = 0.0;   ///< the same in time steps
};
/// t_c of the lightest pair of `p` (the shortest collision); an overdamped pair (no oscillation)
/// is bounded by the undamped time pi / sqrt(kn/m_red). Needs at least two particles.
ContactTime lightestPairContactTime(const Particles& p, const ContactParameters& c, double dt);

} // namespace dem
