#pragma once
// The colour maps of dem-render's snapshots, as tables with linear interpolation in sRGB between
// equally spaced nodes (what matplotlib's LinearSegmentedColormap does, without its 256-entry
// quantisation), so that a value's colour is a documented function a test can recompute.
//
// * kRdBuR: matplotlib's "RdBu_r", the 11-class ColorBrewer RdBu scheme (Cynthia Brewer,
//   colorbrewer2.org; matplotlib _cm.py `_RdBu_data`) reversed: dark blue at 0, near white
//   (#f7f7f7) at 1/2, dark red at 1. The paper's snapshots colour compression red and tension
//   blue; every signed field uses it, centred at zero.
// * kViridis: matplotlib's "viridis" (van der Walt and Smith, CC0; matplotlib _cm_listed.py
//   `_viridis_data`, 256 entries), perceptually uniform, for unsigned fields.
#include <array>
#include <string_view>

namespace dem::render {

/// A colour with components in [0, 1] (sRGB).
struct Rgb {
    double r = 0.0, g = 0.0, b = 0.0;
    bool operator==(const Rgb&) const = default;
};

enum class ColourMap { kRdBuR, kViridis };

/// The map at t (clamped to [0, 1]; NaN maps to 0): the nodes' colours linearly interpolated.
Rgb colourAt(ColourMap map, double t);
/// The matplotlib name of the map ("RdBu_r", "viridis").
std::string_view colourMapName(ColourMap map);
/// How many nodes the table has (11, 256); node k sits at t = k / (nodes - 1).
int colourMapNodes(ColourMap map);

/// A value's place on a colour bar [lo, hi]: (value - lo) / (hi - lo), clamped by colourAt.
inline double barPosition(double value, double lo, double hi) {
    return (value - lo) / (hi - lo);
}

} // namespace dem::render
