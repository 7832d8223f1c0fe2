#pragma once
// The run file's layout as the writer and the reader share it (private to libdem/format): dataset
// names and column counts of schemas/run-file.md.
#include "libdem/format/h5.hpp"
#include "libdem/format/schema.hpp"

#include <cstddef>

namespace dem::layout {

inline const char* const kFrameStep = "/particles/all/position/step";
inline const char* const kFrameTime = "/particles/all/position/time";
inline constexpr int kStateColumns = 8; // x y vx vy omega fx fy torque
inline constexpr int kBoxColumns =
    8; // lx ly xlo ylo shear_rate dt reference_offset reference_strain
inline constexpr std::size_t kTextWidth =
    4096; // bytes per parameters text or event detail (NUL included)

/// Time-dependent frame elements: name under /particles/all and trailing shape (N = 0 marker).
struct FrameElement {
    const char* name;
    int width; ///< values per particle; 0 for a box element of fixed shape
};
inline const FrameElement kParticleElements[] = {{"position", 3}, {"velocity", 3}, {"force", 3},
                                                 {"omega", 1},    {"torque", 1},   {"pressure", 1}};
inline const char* const kBoxElements[] = {"box/edges", "box/lees_edwards/offset",
                                           "box/lees_edwards/shear_velocity"};
inline const char* const kCheckpointDoubles[] = {"time", "strain"};
/// 1.5: each frame's interacting pairs, a flat table with per-frame row ranges (as checkpoints'
/// contacts): first and count by frame; ids, normal (F_c, F_d) and tangential (x, y) by pair.
inline const char* const kPairGroup = "/pairs";
inline const char* const kPairFrameColumns[] = {"first", "count"};
inline const char* const kEventStrings[] = {"wall_clock", "kind", "detail"};

} // namespace dem::layout
