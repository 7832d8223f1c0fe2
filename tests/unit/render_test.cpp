// dem-render's drawing without files: the colour maps against their published tables, a field's
// colour on its bar, the periodic and Lees-Edwards images of a shape, the page layout, and a
// rendering in memory of a hand-made frame whose pixels are checked where its disks and their
// images must be.
#include "dem-render/colormap.hpp"
#include "dem-render/render.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

namespace {

using dem::render::ColourMap;
using dem::render::Field;
using dem::render::Rgb;
using dem::render::Shift;

Rgb bytes(int r, int g, int b) {
    return {r / 255.0, g / 255.0, b / 255.0};
}

void expectNear(const Rgb& got, const Rgb& want, double tol = 1e-12) {
    EXPECT_NEAR(got.r, want.r, tol);
    EXPECT_NEAR(got.g, want.g, tol);
    EXPECT_NEAR(got.b, want.b, tol);
}

/// Relative luminance of an sRGB colour (WCAG 2): the lightness viridis makes monotonic.
double luminance(const Rgb& c) {
    const auto lin = [](double v) {
        return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4);
    };
    return 0.2126 * lin(c.r) + 0.7152 * lin(c.g) + 0.0722 * lin(c.b);
}

// Guards the RdBu_r table: the ColorBrewer RdBu nodes, reversed, at t = k/10, with the near-white
// #f7f7f7 at the centre, and linear interpolation between two nodes.
TEST(UnitRenderColourMap, RdBuReversedIsColorBrewerRdBuFromBlueToRed) {
    expectNear(colourAt(ColourMap::kRdBuR, 0.0), bytes(0x05, 0x30, 0x61));
    expectNear(colourAt(ColourMap::kRdBuR, 0.1), bytes(0x21, 0x66, 0xac));
    expectNear(colourAt(ColourMap::kRdBuR, 0.5), bytes(0xf7, 0xf7, 0xf7));
    expectNear(colourAt(ColourMap::kRdBuR, 0.9), bytes(0xb2, 0x18, 0x2b));
    expectNear(colourAt(ColourMap::kRdBuR, 1.0), bytes(0x67, 0x00, 0x1f));
    // Halfway between #f7f7f7 (t = 0.5) and #fddbc7 (t = 0.6).
    expectNear(colourAt(ColourMap::kRdBuR, 0.55),
               {(0xf7 + 0xfd) / 510.0, (0xf7 + 0xdb) / 510.0, (0xf7 + 0xc7) / 510.0});
    EXPECT_EQ(colourMapNodes(ColourMap::kRdBuR), 11);
    EXPECT_EQ(colourMapName(ColourMap::kRdBuR), "RdBu_r");
}

// Guards the clamp: values beyond the bar take its end colours, NaN the low end (no crash).
TEST(UnitRenderColourMap, OutOfRangeValuesTakeTheEndColours) {
    for (ColourMap m : {ColourMap::kRdBuR, ColourMap::kViridis}) {
        EXPECT_EQ(colourAt(m, -5.0), colourAt(m, 0.0));
        EXPECT_EQ(colourAt(m, 7.0), colourAt(m, 1.0));
        EXPECT_EQ(colourAt(m, std::numeric_limits<double>::quiet_NaN()), colourAt(m, 0.0));
    }
}

// Guards the viridis table: matplotlib's first and last entries, 256 nodes, and its defining
// property, a luminance that rises monotonically (a perceptually ordered map).
TEST(UnitRenderColourMap, ViridisIsMatplotlibsTableWithRisingLuminance) {
    EXPECT_EQ(colourMapNodes(ColourMap::kViridis), 256);
    expectNear(colourAt(ColourMap::kViridis, 0.0), {0.267004, 0.004874, 0.329415});
    expectNear(colourAt(ColourMap::kViridis, 1.0), {0.993248, 0.906157, 0.143936});
    expectNear(colourAt(ColourMap::kViridis, 128.0 / 255.0), {0.127568, 0.566949, 0.550556});
    double last = -1.0;
    for (int k = 0; k < 256; ++k) {
        const double l = luminance(colourAt(ColourMap::kViridis, k / 255.0));
        EXPECT_GT(l, last) << "node " << k;
        last = l;
    }
}

// Guards the paper's colouring: compression red, tension blue, zero near white; the bar spans
// [-range, range]; spin-magnitude uses viridis on [0, range]; species are two flat colours.
TEST(UnitRenderColourMap, FieldValuesMapToThePapersColours) {
    const dem::render::FieldScale p = dem::render::fieldScale(Field::kPressure, 2.0, 3.0);
    EXPECT_EQ(p.lo, -3.0);
    EXPECT_EQ(p.hi, 3.0);
    expectNear(colourOf(p, 0.0), bytes(0xf7, 0xf7, 0xf7));
    expectNear(colourOf(p, 3.0), bytes(0x67, 0x00, 0x1f));  // compression: dark red
    expectNear(colourOf(p, -3.0), bytes(0x05, 0x30, 0x61)); // tension: dark blue
    expectNear(colourOf(p, 1.5), colourAt(ColourMap::kRdBuR, 0.75));
    const Rgb squeezed = colourOf(p, 1.0);
    EXPECT_GT(squeezed.r, squeezed.b);
    const dem::render::FieldScale s = dem::render::fieldScale(Field::kSpinMagnitude, 1.0, 10.0);
    EXPECT_EQ(s.lo, 0.0);
    expectNear(colourOf(s, 5.0), colourAt(ColourMap::kViridis, 0.5));
    const dem::render::FieldScale sp = dem::render::fieldScale(Field::kSpecies, 1.0, 3.0);
    expectNear(colourOf(sp, 1.0), bytes(0x6b, 0xae, 0xd6));
    expectNear(colourOf(sp, 2.0), bytes(0xfd, 0x8d, 0x3c));
    EXPECT_EQ(dem::render::defaultRange(Field::kPressure), 3.0);
    EXPECT_EQ(dem::render::defaultRange(Field::kSpin), 10.0);
}

dem::Frame handMadeFrame() {
    dem::Frame f;
    f.lx = 10.0;
    f.ly = 10.0;
    f.offset = 3.0;
    f.shear_velocity = 0.1; // rate 0.01
    f.particles.resize(3);
    const double x[] = {5.0, 2.0, 9.6}, y[] = {5.0, 9.5, 3.0}, r[] = {1.0, 1.0, 0.8};
    for (std::size_t i = 0; i < 3; ++i) {
        f.particles.id[i] = static_cast<std::int64_t>(i);
        f.particles.type[i] = i == 2 ? 1 : 2;
        f.particles.x[i] = x[i];
        f.particles.y[i] = y[i];
        f.particles.radius[i] = r[i];
        f.particles.omega[i] = 0.01 * (static_cast<double>(i) - 1.0);
        f.particles.torque[i] = 1.0 + static_cast<double>(i);
    }
    f.pressure = {1.5, -2.0, 0.5};
    return f;
}

// Guards the divisors: p_rms and tau_rms over every particle, -rate/2 for the spin, and a frame
// without shear refused.
TEST(UnitRenderColourMap, DivisorsAreTheFramesRmsAndHalfTheRate) {
    dem::Frame f = handMadeFrame();
    EXPECT_NEAR(dem::render::frameDivisor(Field::kPressure, f),
                std::sqrt((1.5 * 1.5 + 2.0 * 2.0 + 0.5 * 0.5) / 3.0), 1e-15);
    EXPECT_NEAR(dem::render::frameDivisor(Field::kTorque, f), std::sqrt(14.0 / 3.0), 1e-15);
    EXPECT_NEAR(dem::render::frameDivisor(Field::kSpin, f), -0.005, 1e-15);
    EXPECT_NEAR(dem::render::frameDivisor(Field::kSpinMagnitude, f), 0.005, 1e-15);
    EXPECT_NEAR(dem::render::scaledValue(Field::kSpin, f, 0, -0.005), 2.0, 1e-12);
    f.shear_velocity = 0.0;
    EXPECT_THROW((void)dem::render::frameDivisor(Field::kSpin, f), std::invalid_argument);
    f.pressure.assign(3, 0.0);
    EXPECT_THROW((void)dem::render::frameDivisor(Field::kPressure, f), std::invalid_argument);
}

std::vector<Shift> shifts(const dem::render::Cell& c, double x, double y, double r) {
    std::vector<Shift> out;
    imageShifts(c, x - r, x + r, y - r, y + r, out);
    return out;
}

// Guards the image rule (translations in the documented order: m = 0, -1, 1, n rising): an
// interior disk is drawn once; one straddling the top also at the
// bottom shifted by -offset (wrapped by lx), one straddling the bottom at the top shifted by
// +offset, one straddling a side on the other side, and one at a corner in every cell it enters;
// a disk touching an edge from inside has no image.
TEST(UnitRenderGeometry, ImagesFollowTheLeesEdwardsConvention) {
    const dem::render::Cell c{0.0, 0.0, 10.0, 10.0, 3.0};
    EXPECT_EQ(shifts(c, 5.0, 5.0, 1.0), (std::vector<Shift>{{0.0, 0.0}}));
    EXPECT_EQ(shifts(c, 5.0, 9.0, 1.0), (std::vector<Shift>{{0.0, 0.0}})); // touches the top
    EXPECT_EQ(shifts(c, 5.0, 9.5, 1.0), (std::vector<Shift>{{0.0, 0.0}, {-3.0, -10.0}}));
    // (2 - 3, -0.5) wraps to (9, -0.5).
    EXPECT_EQ(shifts(c, 2.0, 9.5, 0.8), (std::vector<Shift>{{0.0, 0.0}, {7.0, -10.0}}));
    // Across the bottom: (8 + 3, 10.3) wraps to (1, 10.3).
    EXPECT_EQ(shifts(c, 8.0, 0.3, 0.5), (std::vector<Shift>{{0.0, 0.0}, {-7.0, 10.0}}));
    EXPECT_EQ(shifts(c, 9.6, 3.0, 0.8), (std::vector<Shift>{{-10.0, 0.0}, {0.0, 0.0}}));
    // Top-right corner: itself, its left image, and below at x - 3 (no x wrap needed).
    EXPECT_EQ(shifts(c, 9.6, 9.6, 0.8),
              (std::vector<Shift>{{-10.0, 0.0}, {0.0, 0.0}, {-3.0, -10.0}}));
    // Straddling the top where x - offset also straddles the left edge: both x images below.
    EXPECT_EQ(shifts(c, 3.2, 9.6, 0.8),
              (std::vector<Shift>{{0.0, 0.0}, {-3.0, -10.0}, {7.0, -10.0}}));
    // The offset enters only across y; a zero offset is an ordinary periodic box.
    const dem::render::Cell plain{0.0, 0.0, 10.0, 10.0, 0.0};
    EXPECT_EQ(shifts(plain, 2.0, 9.5, 1.0), (std::vector<Shift>{{0.0, 0.0}, {0.0, -10.0}}));
    // A cell with an origin.
    const dem::render::Cell moved{-5.0, -5.0, 10.0, 10.0, 3.0};
    EXPECT_EQ(shifts(moved, 0.0, 4.5, 1.0), (std::vector<Shift>{{0.0, 0.0}, {-3.0, -10.0}}));
}

dem::render::Figure oneSnapshot(const dem::Frame& frame, double size) {
    dem::render::Figure fig;
    fig.size = size;
    fig.panels.push_back({&frame, dem::render::fieldScale(Field::kPressure, 1.0, 3.0), false});
    fig.row_labels.push_back("p_i / p_rms");
    return fig;
}

// Guards the page geometry: the cell's larger side is `size`, its corner at the margin (below the
// title band when there is a title), y pointing down the page, and the figure's size.
TEST(UnitRenderGeometry, LayoutPlacesCellsAtTheDocumentedPositions) {
    const dem::Frame frame = handMadeFrame();
    dem::render::Figure fig = oneSnapshot(frame, 200.0);
    dem::render::FigureLayout l = layoutFigure(fig);
    ASSERT_EQ(l.panels.size(), 1u);
    const dem::render::PageTransform& t = l.panels[0];
    EXPECT_EQ(t.left, dem::render::kMargin);
    EXPECT_EQ(t.top, dem::render::kMargin);
    EXPECT_EQ(t.scale, 20.0);
    EXPECT_EQ(t.x(0.0), 10.0);
    EXPECT_EQ(t.x(10.0), 210.0);
    EXPECT_EQ(t.y(10.0), 10.0); // the top of the cell
    EXPECT_EQ(t.y(0.0), 210.0);
    EXPECT_EQ(l.width, 10 + 200 + 150 + 10);
    EXPECT_EQ(l.height, 10 + 200 + 10);
    fig.column_titles.push_back("a title");
    l = layoutFigure(fig);
    EXPECT_EQ(l.panels[0].top, dem::render::kMargin + dem::render::kTitleBand);
    EXPECT_EQ(l.height, 10 + 24 + 200 + 10);

    // Two columns of different boxes, three rows: each cell's larger side is `size`, columns as
    // wide and rows as high as their largest cell.
    dem::Frame wide = frame;
    wide.lx = 20.0;
    dem::render::Figure grid;
    grid.rows = 3;
    grid.columns = 2;
    grid.size = 200.0;
    for (int r = 0; r < 3; ++r)
        for (const dem::Frame* f : {&frame, static_cast<const dem::Frame*>(&wide)})
            grid.panels.push_back({f, dem::render::fieldScale(Field::kTorque, 1.0, 3.0), false});
    l = layoutFigure(grid);
    EXPECT_EQ(l.panels[1].scale, 10.0);
    EXPECT_EQ(l.panels[1].left, 10.0 + 200.0 + 12.0);
    EXPECT_EQ(l.panels[3].top, 10.0 + 200.0 + 12.0);
    EXPECT_EQ(l.width, 10 + 200 + 12 + 200 + 150 + 10);
    EXPECT_EQ(l.height, 10 + 3 * 200 + 2 * 12 + 10);
    grid.panels.pop_back();
    EXPECT_THROW((void)layoutFigure(grid), std::invalid_argument);
}

std::array<std::uint8_t, 3> pixelAt(const dem::render::Raster& r,
                                    const dem::render::PageTransform& t, double x, double y) {
    return r.at(static_cast<int>(std::floor(t.x(x))), static_cast<int>(std::floor(t.y(y))));
}

void expectPixel(const std::array<std::uint8_t, 3>& got, const Rgb& want, const char* what) {
    EXPECT_NEAR(got[0], want.r * 255.0, 1.0) << what;
    EXPECT_NEAR(got[1], want.g * 255.0, 1.0) << what;
    EXPECT_NEAR(got[2], want.b * 255.0, 1.0) << what;
}

// Guards what a snapshot shows: each disk's centre has the colour of its value; the disk
// straddling the top appears at the bottom at x - offset (wrapped), and neither unshifted nor at
// x + offset; the disk straddling the right edge appears at the left; the gaps are white.
TEST(UnitRenderGeometry, RenderedPixelsShowDisksAndTheirImages) {
    const dem::Frame frame = handMadeFrame();
    const dem::render::Figure fig = oneSnapshot(frame, 200.0);
    const dem::render::FigureLayout l = layoutFigure(fig);
    const dem::render::Raster r = rasterise(fig, l);
    ASSERT_EQ(r.width, l.width);
    ASSERT_EQ(r.height, l.height);
    const dem::render::PageTransform& t = l.panels[0];
    const dem::render::FieldScale& s = fig.panels[0].scale;
    const Rgb white{1.0, 1.0, 1.0};
    expectPixel(pixelAt(r, t, 5.0, 5.0), colourOf(s, 1.5), "disk 0 at its centre");
    expectPixel(pixelAt(r, t, 2.0, 9.5), colourOf(s, -2.0), "disk 1 at its centre");
    expectPixel(pixelAt(r, t, 9.6, 3.0), colourOf(s, 0.5), "disk 2 at its centre");
    // Disk 1 reaches 0.5 above the top: its image below covers y in [0, 0.5) at x = 2 - 3 + 10.
    expectPixel(pixelAt(r, t, 9.0, 0.25), colourOf(s, -2.0), "disk 1's image below, at x - offset");
    expectPixel(pixelAt(r, t, 2.0, 0.25), white, "nothing below disk 1 without the offset");
    expectPixel(pixelAt(r, t, 5.0, 0.25), white, "nothing at x + offset");
    // Disk 2 reaches 0.4 past the right edge.
    expectPixel(pixelAt(r, t, 0.2, 3.0), colourOf(s, 0.5), "disk 2's image at the left");
    expectPixel(pixelAt(r, t, 5.0, 8.0), white, "a gap");
    // Outside the cell: the page is white, and the box outline is black.
    expectPixel(r.at(5, 5), white, "the margin");
    // The box outline: one pixel just outside the cell.
    expectPixel(r.at(static_cast<int>(t.left + 100.0), static_cast<int>(t.top) - 1),
                {0.0, 0.0, 0.0}, "the top edge of the box");
}

// Guards the movie file names and the formats the extension names.
TEST(UnitRenderGeometry, SequenceNamesAndFormats) {
    EXPECT_EQ(dem::render::sequenceName("movie/f_%04d.png", 7), "movie/f_0007.png");
    EXPECT_EQ(dem::render::sequenceName("f%d.png", 12), "f12.png");
    EXPECT_EQ(dem::render::sequenceName("f_%02d.png", 123), "f_123.png");
    for (const char* bad : {"f.png", "f_%d_%d.png", "f_%s.png", "f_%0d.png", "100%_%d.png"})
        EXPECT_THROW((void)dem::render::sequenceName(bad, 0), std::invalid_argument) << bad;
    EXPECT_EQ(dem::render::formatOf("a.png"), dem::render::Format::kPng);
    EXPECT_EQ(dem::render::formatOf("dir.x/a.SVG"), dem::render::Format::kSvg);
    EXPECT_EQ(dem::render::formatOf("a.pdf"), dem::render::Format::kPdf);
    EXPECT_FALSE(dem::render::formatOf("a.jpg"));
    EXPECT_FALSE(dem::render::formatOf("png"));
    EXPECT_EQ(dem::render::parseField("spin-magnitude"), Field::kSpinMagnitude);
    EXPECT_FALSE(dem::render::parseField("velocity"));
}

} // namespace
