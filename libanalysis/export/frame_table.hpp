#pragma once
// Text tables of a stored frame, for interoperability with spreadsheets, numpy and other codes.
#include "libdem/format/run_file.hpp"

#include <ostream>

namespace dem::analysis {

/// Columns id,type,diameter,x,y,vx,vy,omega,fx,fy,torque,pressure; one row per particle sorted by
/// id; every number with max_digits10 significant digits, so text round-trips to the same doubles.
void writeFrameCsv(std::ostream& out, const Frame& frame);

} // namespace dem::analysis
