#pragma once
// A contact's tangential spring as plain values, keyed by particle ids: what checkpoints store and
// the engine's contact history exports and imports. Units: d0.
#include <cstdint>

namespace dem {

/// One contact's tangential spring keyed by particle ids (id_i < id_j), as stored in files.
struct ContactRecord {
    std::int64_t id_i;
    std::int64_t id_j;
    double sx; ///< spring of the (i, j) evaluation; the (j, i) one is its exact negation
    double sy;
};

} // namespace dem
