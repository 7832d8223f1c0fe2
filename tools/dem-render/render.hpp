#pragma once
// dem-render's drawing, apart from its command line: which colour a particle's field value gets,
// where the periodic and Lees-Edwards images of a disk or a contact line fall, the layout of a
// figure (a grid of snapshots with column titles and one colour bar per row), and its rendering
// with cairo to PNG, SVG or PDF from one drawing code. Plain values in, a file or pixels out; it
// reads no run file itself and uses nothing of the engine.
//
// Page units are pixels for PNG and points for SVG and PDF (one to one), x to the right and y
// down; the cell's y axis points up, so world (x, y) is page (left + (x - xlo) s,
// top + (ylo + ly - y) s) with s page units per d0.
#include "colormap.hpp"

#include "libdem/format/records.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dem::render {

// ---------------------------------------------------------------------------------------------
// Fields and their colours

enum class Field { kPressure, kTorque, kSpin, kSpinMagnitude, kSpecies };

/// The field named `name` (as --field spells it), or none.
std::optional<Field> parseField(std::string_view name);
std::string_view fieldName(Field field);
/// "pressure, torque, spin, spin-magnitude, species": the names, for messages and --help.
std::string fieldNames();

/// The default half-width of the colour bar in the field's scaled units: 3 rms for pressure and
/// torque; 10 for omega_i / (-rate/2) (and [0, 10] for |omega_i| / (rate/2)): spins are broad,
/// with a median of |omega_i|/(rate/2) near 2.5 and a 90th percentile near 10 in the default
/// scene, so that rotation of the affine size (1) is pale and the bulk of the spins is resolved.
double defaultRange(Field field);

/// What a field's colours mean: each value is divided by `divisor` and the bar spans [lo, hi].
struct FieldScale {
    Field field = Field::kPressure;
    double divisor = 1.0; ///< p_rms, tau_rms, -rate/2, rate/2; 1 for species
    double lo = -3.0, hi = 3.0;
};

/// The colour bar of `field` with half-width `range`: [-range, range] for the signed fields,
/// [0, range] for spin-magnitude; species ignores both.
FieldScale fieldScale(Field field, double divisor, double range);

/// The frame's own divisor: p_rms and tau_rms, the root mean square over every particle (as
/// dem-dist normalises); -rate/2 for spin and rate/2 for spin-magnitude, rate = shear_velocity/ly
/// (the affine flow's spin is -rate/2); 1 for species. Throws std::invalid_argument for a frame
/// with nothing to divide by (all values zero, or no shear for the spins).
double frameDivisor(Field field, const Frame& frame);

/// Particle i's value of the field over `divisor` (species: its type, 1 or 2).
double scaledValue(Field field, const Frame& frame, std::size_t i, double divisor);

/// The colour map of a field: RdBu_r for pressure, torque and spin (centred at zero when the bar
/// is symmetric), viridis for spin-magnitude (unused for species).
ColourMap colourMapOf(Field field);

/// The flat colours of species 1 (small: #6baed6, ColorBrewer Blues) and 2 (large: #fd8d3c,
/// ColorBrewer Oranges); any other type is grey.
Rgb speciesColour(int type);

/// The colour of a scaled value on the scale's bar (species: speciesColour of the value).
Rgb colourOf(const FieldScale& scale, double scaled);

/// The colour bar's label, e.g. "p_i / p_rms" (pressure), "tau_i / tau_rms", "omega_i / (-rate/2)".
std::string fieldLabel(Field field);
/// The unit of the divisor: kn (pressure), kn d0^2 (torque), sqrt(kn/m0) (spins); empty for
/// species.
std::string divisorUnit(Field field);

// ---------------------------------------------------------------------------------------------
// Geometry: the cell and the images of a shape

/// The primary cell [xlo, xlo + lx) x [ylo, ylo + ly) and the Lees-Edwards offset in [0, lx).
struct Cell {
    double xlo = 0.0, ylo = 0.0, lx = 1.0, ly = 1.0, offset = 0.0;
};
Cell cellOf(const Frame& frame);

struct Shift {
    double dx = 0.0, dy = 0.0;
    bool operator==(const Shift&) const = default;
};

/// Appends to `out` every lattice translation n (lx, 0) + m (offset, ly), m in {-1, 0, 1}, that
/// brings the rectangle [x0, x1] x [y0, y1] (the bounding box of a shape near the cell, e.g. a
/// disk of a frame) to overlap the interior of the cell; in the order m = 0, -1, 1, n rising.
/// So a disk straddling the top edge also appears at the bottom at (x - offset, y - ly), wrapped
/// in x, as the run file's convention puts the image of the cell below (schemas/run-file.md).
void imageShifts(const Cell& cell, double x0, double x1, double y0, double y1,
                 std::vector<Shift>& out);

/// A cell on the page.
struct PageTransform {
    double left = 0.0, top = 0.0; ///< page position of the cell's corner (xlo, ylo + ly)
    double scale = 1.0;           ///< page units per d0
    Cell cell;
    double x(double world_x) const { return left + (world_x - cell.xlo) * scale; }
    double y(double world_y) const { return top + (cell.ylo + cell.ly - world_y) * scale; }
    double width() const { return cell.lx * scale; }
    double height() const { return cell.ly * scale; }
};

// ---------------------------------------------------------------------------------------------
// Figures

/// One snapshot: a frame coloured by a field, optionally with its contact network.
struct Panel {
    const Frame* frame = nullptr;
    FieldScale scale;
    bool contacts = false; ///< needs frame->pairs
};

/// A grid of panels, row-major, with a title above each column and a colour bar (with its label)
/// at the end of each row, whose scale is the row's first panel's.
struct Figure {
    int rows = 1, columns = 1;
    std::vector<Panel> panels;
    std::vector<std::string> column_titles; ///< one per column (empty: no title band)
    std::vector<std::string> row_labels;    ///< each row's colour bar label; '\n' breaks lines
    double size = 800.0;                    ///< the larger side of each cell, in page units
};

struct Rect {
    double left = 0.0, top = 0.0, width = 0.0, height = 0.0;
};

/// Where everything goes: integer page size, each panel's transform (row-major) and each row's
/// colour bar.
struct FigureLayout {
    int width = 0, height = 0;
    std::vector<PageTransform> panels;
    std::vector<Rect> bars;
};

/// Each cell is scaled so that its larger side is `size`; cells are `kGap` apart, within a margin
/// `kMargin`, below a title band `kTitleBand` when any column has a title, and the colour bars
/// take a band `kBarBand` on the right. Throws std::invalid_argument for a malformed figure.
FigureLayout layoutFigure(const Figure& figure);
constexpr double kMargin = 10.0, kGap = 12.0, kTitleBand = 24.0, kBarBand = 150.0;

// The contact network's style (documented in the README): a contact (F_c > 0) is a solid line of
// width kContactWidth * F_n / <F_n> d0 (F_n = F_c + F_d, <F_n> the frame's mean over its
// contacts), at least half a page unit; an attractive-shell pair (F_c <= 0) a dashed green line
// of width kShellWidth d0, at least one page unit (thinner, it vanishes in a large system).
constexpr double kContactWidth = 0.1, kShellWidth = 0.06, kShellDash = 0.15;

/// An in-memory rendering (what a PNG holds): 8-bit RGB by row, top row first.
struct Raster {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgb;
    std::array<std::uint8_t, 3> at(int x, int y) const {
        const std::size_t k = 3 * (static_cast<std::size_t>(y) * width + x);
        return {rgb[k], rgb[k + 1], rgb[k + 2]};
    }
};
Raster rasterise(const Figure& figure, const FigureLayout& layout);

enum class Format { kPng, kSvg, kPdf };
/// The format the file name's extension names (.png, .svg, .pdf, any case), or none.
std::optional<Format> formatOf(const std::string& path);

/// Writes the figure to `path` in the format its extension names: rendered to `path`.partial,
/// then renamed onto `path`. An existing `path` is never replaced: one with the very bytes is left
/// as it is (returns false: up to date), any other is refused (std::runtime_error naming it,
/// nothing written). Throws std::invalid_argument for an unknown extension.
bool writeFigure(const Figure& figure, const FigureLayout& layout, const std::string& path);

/// The name of frame k in a sequence: `pattern` with its one printf conversion %d or %0Nd
/// (N a digit count, 1 to 9) replaced by k. Throws std::invalid_argument when `pattern` has no
/// such conversion, more than one, or any other '%'.
std::string sequenceName(const std::string& pattern, std::size_t k);

} // namespace dem::render
