#pragma once
// One interacting pair of a frame as plain values, keyed by particle ids: what the engine reports
// of a sampled step's pair loop and run files store with each frame (schema 1.5).
#include <cstdint>

namespace dem {

/// One interacting pair (r < l_c) and the forces on i from j that the pair kernel applied at the
/// step (eqs. fc, fd, ft). Signs as the contact law: n_ij = (r_i - r_j) / r, a positive normal
/// force pushes i away from j; the force on j is the negation. A contact (r < d_ij) has
/// normal_conservative > 0; a pair in the attractive shell d_ij <= r < l_c has
/// normal_conservative <= 0 and no dissipative or tangential force. Units kn d0.
struct FramePair {
    std::int64_t id_i = 0, id_j = 0;  ///< id_i < id_j
    double normal_conservative = 0.0; ///< F_c of eq. (fc): repulsion > 0, attraction < 0
    double normal_dissipative = 0.0;  ///< F_d = -eta_n v_n of eq. (fd)
    double tangential_x = 0.0, tangential_y = 0.0; ///< F_t on i of eq. (ft), lab frame

    bool operator==(const FramePair&) const = default;
};

} // namespace dem
