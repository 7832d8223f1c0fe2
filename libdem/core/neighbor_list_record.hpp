#pragma once
// A neighbour list as plain values: what checkpoints store so that a restart rebuilds the very list
// (and so the summation order) of the interrupted run. Units: d0; per-particle vectors are indexed
// by particle (the list's storage order inside the engine, id order in Simulation's and files').
#include <cstdint>
#include <vector>

namespace dem {

/// What determines the list: the positions it was built from and the box at that step, plus
/// the references the skin criterion measures displacements from (the build positions moved
/// with every periodic wrap since). Stored in checkpoints, so a restart rebuilds the very
/// list (and summation order) the interrupted run was using.
struct NeighborListRecord {
    std::int64_t step = 0;
    double offset = 0.0;      ///< box offset at the build
    double strain = 0.0;      ///< box strain at the build
    std::vector<double> x, y; ///< positions at the build, by storage index
    /// The build positions moved with every periodic wrap since, by storage index.
    std::vector<double> ref_x, ref_y;
    /// The skin criterion's sheared-frame x references (DisplacementReferences::sheared_x);
    /// empty where unrecorded (a file of schema 1.1): restore() then builds afresh.
    std::vector<double> sheared_ref_x;
    /// The list's skin; 0 where unrecorded (a file of schema 1.2 or older): restore() then
    /// keeps the list's present skin.
    double skin = 0.0;
};
} // namespace dem
