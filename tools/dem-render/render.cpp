#include "render.hpp"

#include "libdem/core/lees_edwards_box.hpp"

#include <cairo-pdf.h>
#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <numbers>
#include <stdexcept>

namespace dem::render {

// ---------------------------------------------------------------------------------------------
// Fields

namespace {

struct FieldEntry {
    Field field;
    std::string_view name;
};
constexpr FieldEntry kFields[] = {{Field::kPressure, "pressure"},
                                  {Field::kTorque, "torque"},
                                  {Field::kSpin, "spin"},
                                  {Field::kSpinMagnitude, "spin-magnitude"},
                                  {Field::kSpecies, "species"}};

double rootMeanSquare(const std::vector<double>& v) {
    double sum = 0.0;
    for (double x : v)
        sum += x * x;
    return v.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(v.size()));
}

} // namespace

std::optional<Field> parseField(std::string_view name) {
    for (const FieldEntry& e : kFields)
        if (e.name == name) return e.field;
    return std::nullopt;
}

std::string_view fieldName(Field field) {
    for (const FieldEntry& e : kFields)
        if (e.field == field) return e.name;
    return "?";
}

std::string fieldNames() {
    std::string s;
    for (const FieldEntry& e : kFields)
        s += (s.empty() ? "" : ", ") + std::string(e.name);
    return s;
}

double defaultRange(Field field) {
    return field == Field::kSpin || field == Field::kSpinMagnitude ? 10.0 : 3.0;
}

FieldScale fieldScale(Field field, double divisor, double range) {
    if (field == Field::kSpecies) return {field, 1.0, 0.5, 2.5};
    if (field == Field::kSpinMagnitude) return {field, divisor, 0.0, range};
    return {field, divisor, -range, range};
}

double frameDivisor(Field field, const Frame& frame) {
    const double rate = frame.ly > 0.0 ? frame.shear_velocity / frame.ly : 0.0;
    double d = 1.0;
    switch (field) {
    case Field::kPressure:
        d = rootMeanSquare(frame.pressure);
        if (!(d > 0.0) || !std::isfinite(d))
            throw std::invalid_argument("its particle pressures are all zero (p_rms = 0): "
                                        "nothing to scale them by");
        break;
    case Field::kTorque:
        d = rootMeanSquare(frame.particles.torque);
        if (!(d > 0.0) || !std::isfinite(d))
            throw std::invalid_argument("its torques are all zero (tau_rms = 0): nothing to "
                                        "scale them by");
        break;
    case Field::kSpin:
    case Field::kSpinMagnitude:
        if (!(rate != 0.0) || !std::isfinite(rate))
            throw std::invalid_argument("it is not sheared (rate 0): no rate to scale the spin by");
        d = field == Field::kSpin ? -0.5 * rate : 0.5 * std::abs(rate);
        break;
    case Field::kSpecies:
        break;
    }
    return d;
}

double scaledValue(Field field, const Frame& frame, std::size_t i, double divisor) {
    switch (field) {
    case Field::kPressure:
        return frame.pressure[i] / divisor;
    case Field::kTorque:
        return frame.particles.torque[i] / divisor;
    case Field::kSpin:
        return frame.particles.omega[i] / divisor;
    case Field::kSpinMagnitude:
        return std::abs(frame.particles.omega[i]) / divisor;
    case Field::kSpecies:
        return frame.particles.type[i];
    }
    return 0.0;
}

ColourMap colourMapOf(Field field) {
    return field == Field::kSpinMagnitude ? ColourMap::kViridis : ColourMap::kRdBuR;
}

Rgb speciesColour(int type) {
    if (type == 1) return {0x6b / 255.0, 0xae / 255.0, 0xd6 / 255.0};
    if (type == 2) return {0xfd / 255.0, 0x8d / 255.0, 0x3c / 255.0};
    return {0.6, 0.6, 0.6};
}

Rgb colourOf(const FieldScale& scale, double scaled) {
    if (scale.field == Field::kSpecies) return speciesColour(static_cast<int>(scaled));
    return colourAt(colourMapOf(scale.field), barPosition(scaled, scale.lo, scale.hi));
}

std::string fieldLabel(Field field) {
    switch (field) {
    case Field::kPressure:
        return "p_i / p_rms";
    case Field::kTorque:
        return "\u03c4_i / \u03c4_rms";
    case Field::kSpin:
        return "\u03c9_i / (\u2212rate/2)";
    case Field::kSpinMagnitude:
        return "|\u03c9_i| / (rate/2)";
    case Field::kSpecies:
        return "species";
    }
    return "";
}

std::string divisorUnit(Field field) {
    switch (field) {
    case Field::kPressure:
        return "kn";
    case Field::kTorque:
        return "kn d0\u00b2";
    case Field::kSpin:
    case Field::kSpinMagnitude:
        return "\u221a(kn/m0)";
    case Field::kSpecies:
        return "";
    }
    return "";
}

// ---------------------------------------------------------------------------------------------
// Geometry

Cell cellOf(const Frame& frame) {
    return {frame.xlo, frame.ylo, frame.lx, frame.ly, frame.offset};
}

void imageShifts(const Cell& cell, double x0, double x1, double y0, double y1,
                 std::vector<Shift>& out) {
    const double xhi = cell.xlo + cell.lx, yhi = cell.ylo + cell.ly;
    for (int m : {0, -1, 1}) {
        const double dy = m * cell.ly;
        if (!(y1 + dy > cell.ylo && y0 + dy < yhi)) continue;
        const double sx = m * cell.offset;
        // A shape within a cell width of the primary cell needs n in [-2, 2] at most (offset in
        // [0, lx)); the test below picks those that overlap.
        for (int n = -2; n <= 2; ++n) {
            const double dx = sx + n * cell.lx;
            if (x1 + dx > cell.xlo && x0 + dx < xhi) out.push_back({dx, dy});
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Layout

FigureLayout layoutFigure(const Figure& figure) {
    if (figure.rows < 1 || figure.columns < 1 ||
        figure.panels.size() != static_cast<std::size_t>(figure.rows * figure.columns))
        throw std::invalid_argument("a figure needs rows x columns panels");
    if (!(figure.size > 0.0)) throw std::invalid_argument("a figure needs a positive size");
    for (const Panel& p : figure.panels)
        if (!p.frame || !(p.frame->lx > 0.0) || !(p.frame->ly > 0.0))
            throw std::invalid_argument("a panel needs a frame with a box");
    const auto panel = [&](int r, int c) -> const Panel& {
        return figure.panels[static_cast<std::size_t>(r * figure.columns + c)];
    };
    const auto scaleOf = [&](const Panel& p) {
        return figure.size / std::max(p.frame->lx, p.frame->ly);
    };
    std::vector<double> widths(static_cast<std::size_t>(figure.columns), 0.0);
    std::vector<double> heights(static_cast<std::size_t>(figure.rows), 0.0);
    for (int r = 0; r < figure.rows; ++r)
        for (int c = 0; c < figure.columns; ++c) {
            const Panel& p = panel(r, c);
            auto& w = widths[static_cast<std::size_t>(c)];
            auto& h = heights[static_cast<std::size_t>(r)];
            w = std::max(w, p.frame->lx * scaleOf(p));
            h = std::max(h, p.frame->ly * scaleOf(p));
        }
    const bool titles = std::any_of(figure.column_titles.begin(), figure.column_titles.end(),
                                    [](const std::string& t) { return !t.empty(); });
    std::vector<double> lefts, tops;
    double x = kMargin;
    for (double w : widths) {
        lefts.push_back(std::round(x));
        x = lefts.back() + w + kGap;
    }
    double y = kMargin + (titles ? kTitleBand : 0.0);
    for (double h : heights) {
        tops.push_back(std::round(y));
        y = tops.back() + h + kGap;
    }
    FigureLayout layout;
    const double bars_left = x - kGap;
    layout.width = static_cast<int>(std::ceil(bars_left + kBarBand + kMargin));
    layout.height = static_cast<int>(std::ceil(y - kGap + kMargin));
    for (int r = 0; r < figure.rows; ++r) {
        bool contacts = false;
        for (int c = 0; c < figure.columns; ++c) {
            const Panel& p = panel(r, c);
            layout.panels.push_back({lefts[static_cast<std::size_t>(c)],
                                     tops[static_cast<std::size_t>(r)], scaleOf(p),
                                     cellOf(*p.frame)});
            contacts = contacts || p.contacts;
        }
        // The contact legend goes below a shortened bar.
        const double h = heights[static_cast<std::size_t>(r)];
        layout.bars.push_back({std::round(bars_left + 14.0), tops[static_cast<std::size_t>(r)],
                               16.0, contacts ? std::max(40.0, h - 60.0) : h});
    }
    return layout;
}

// ---------------------------------------------------------------------------------------------
// Drawing

namespace {

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype(&cairo_destroy)>;

constexpr double kTau = 2.0 * std::numbers::pi;
constexpr Rgb kOutline{0.3, 0.3, 0.3};
constexpr Rgb kContactColour{0.0, 0.0, 0.0};
constexpr Rgb kShellColour{0x1a / 255.0, 0x98 / 255.0, 0x50 / 255.0}; // ColorBrewer RdYlGn green

void setColour(cairo_t* cr, const Rgb& c) {
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

void text(cairo_t* cr, double x, double y, const std::string& s, double size, double align_x,
          double align_y) {
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    cairo_move_to(cr, x - align_x * e.width - e.x_bearing, y - align_y * e.height - e.y_bearing);
    cairo_show_text(cr, s.c_str());
}

double textWidth(cairo_t* cr, const std::string& s, double size) {
    cairo_set_font_size(cr, size);
    cairo_text_extents_t e;
    cairo_text_extents(cr, s.c_str(), &e);
    return e.x_advance;
}

void drawContacts(cairo_t* cr, const Frame& frame, const PageTransform& t) {
    const Particles& p = frame.particles;
    const std::vector<FramePair>& pairs = *frame.pairs;
    LeesEdwardsBox box(frame.lx, frame.ly, 0.0, 1.0);
    box.setOrigin(frame.xlo, frame.ylo);
    box.setReference(0, frame.offset, 0.0);
    const auto index = [&](std::int64_t id) {
        const auto it = std::lower_bound(p.id.begin(), p.id.end(), id);
        if (it == p.id.end() || *it != id)
            throw std::invalid_argument("a pair names particle " + std::to_string(id) +
                                        ", which the frame does not hold");
        return static_cast<std::size_t>(it - p.id.begin());
    };
    double sum = 0.0;
    std::size_t contacts = 0;
    for (const FramePair& q : pairs)
        if (q.normal_conservative > 0.0) {
            sum += q.normal_conservative + q.normal_dissipative;
            ++contacts;
        }
    const double mean = contacts ? sum / static_cast<double>(contacts) : 0.0;
    std::vector<Shift> shifts;
    // Shell pairs underneath, contacts on top.
    for (int pass = 0; pass < 2; ++pass) {
        const bool shell = pass == 0;
        if (shell) {
            const double dash = kShellDash * t.scale;
            cairo_set_dash(cr, &dash, 1, 0.0);
            setColour(cr, kShellColour);
        } else {
            cairo_set_dash(cr, nullptr, 0, 0.0);
            setColour(cr, kContactColour);
        }
        cairo_set_line_cap(cr, shell ? CAIRO_LINE_CAP_BUTT : CAIRO_LINE_CAP_ROUND);
        for (const FramePair& q : pairs) {
            if ((q.normal_conservative > 0.0) == shell) continue;
            const std::size_t i = index(q.id_i), j = index(q.id_j);
            // The line runs from i to the nearest image of j; its images bring in the part
            // beyond an edge, and the line at j.
            const Separation s = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
            const double x0 = p.x[i], y0 = p.y[i], x1 = x0 - s.dx, y1 = y0 - s.dy;
            double width = kShellWidth * t.scale;
            if (!shell) {
                const double fn = q.normal_conservative + q.normal_dissipative;
                width = mean > 0.0 ? kContactWidth * t.scale * std::max(fn, 0.0) / mean : 0.0;
            }
            width = std::max(width, shell ? 1.0 : 0.5);
            const double pad = 0.5 * width / t.scale;
            shifts.clear();
            imageShifts(t.cell, std::min(x0, x1) - pad, std::max(x0, x1) + pad,
                        std::min(y0, y1) - pad, std::max(y0, y1) + pad, shifts);
            cairo_set_line_width(cr, width);
            for (const Shift& d : shifts) {
                cairo_move_to(cr, t.x(x0 + d.dx), t.y(y0 + d.dy));
                cairo_line_to(cr, t.x(x1 + d.dx), t.y(y1 + d.dy));
                cairo_stroke(cr);
            }
        }
    }
    cairo_set_dash(cr, nullptr, 0, 0.0);
}

void drawPanel(cairo_t* cr, const Panel& panel, const PageTransform& t) {
    const Frame& frame = *panel.frame;
    const Particles& p = frame.particles;
    cairo_save(cr);
    cairo_rectangle(cr, t.left, t.top, t.width(), t.height());
    cairo_clip(cr);
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    // Each disk is its outline colour at r + w/2 under its field colour at r - w/2: an outline
    // of width w centred on the rim, as a stroke would draw it, for two fills (a stroke costs
    // cairo several times a fill).
    const double w = std::max(0.35, 0.03 * t.scale);
    std::vector<Shift> shifts;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double r = p.radius[i];
        shifts.clear();
        imageShifts(t.cell, p.x[i] - r, p.x[i] + r, p.y[i] - r, p.y[i] + r, shifts);
        const Rgb c =
            colourOf(panel.scale, scaledValue(panel.scale.field, frame, i, panel.scale.divisor));
        for (const Shift& d : shifts) {
            const double cx = t.x(p.x[i] + d.dx), cy = t.y(p.y[i] + d.dy);
            cairo_new_path(cr);
            cairo_arc(cr, cx, cy, r * t.scale + 0.5 * w, 0.0, kTau);
            setColour(cr, kOutline);
            cairo_fill(cr);
            cairo_arc(cr, cx, cy, std::max(0.0, r * t.scale - 0.5 * w), 0.0, kTau);
            setColour(cr, c);
            cairo_fill(cr);
        }
    }
    if (panel.contacts && frame.pairs) drawContacts(cr, frame, t);
    cairo_restore(cr);
    // The outline just outside the cell, on whole pixels when the corner is (as the layout puts
    // it): a crisp line that covers no disk.
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, t.left - 0.5, t.top - 0.5, t.width() + 1.0, t.height() + 1.0);
    cairo_stroke(cr);
}

void drawSpeciesLegend(cairo_t* cr, const Rect& bar, double scale) {
    const char* names[] = {"small (type 1)", "large (type 2)"};
    for (int k = 0; k < 2; ++k) {
        const double cy = bar.top + 12.0 + 22.0 * k;
        cairo_new_path(cr);
        cairo_arc(cr, bar.left + 8.0, cy, 7.0, 0.0, kTau);
        setColour(cr, speciesColour(k + 1));
        cairo_fill_preserve(cr);
        setColour(cr, kOutline);
        cairo_set_line_width(cr, std::max(0.35, 0.03 * scale));
        cairo_stroke(cr);
        cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
        text(cr, bar.left + 22.0, cy, names[k], 11.0, 0.0, 0.5);
    }
}

void drawColourBar(cairo_t* cr, const FieldScale& scale, const Rect& bar,
                   const std::string& label) {
    const ColourMap map = colourMapOf(scale.field);
    cairo_pattern_t* g = cairo_pattern_create_linear(0.0, bar.top + bar.height, 0.0, bar.top);
    const int nodes = colourMapNodes(map);
    for (int k = 0; k < nodes; ++k) {
        const double t = static_cast<double>(k) / (nodes - 1);
        const Rgb c = colourAt(map, t);
        cairo_pattern_add_color_stop_rgb(g, t, c.r, c.g, c.b);
    }
    cairo_rectangle(cr, bar.left, bar.top, bar.width, bar.height);
    cairo_set_source(cr, g);
    cairo_fill(cr);
    cairo_pattern_destroy(g);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, 0.8);
    cairo_rectangle(cr, bar.left, bar.top, bar.width, bar.height);
    cairo_stroke(cr);
    const int ticks = scale.lo < 0.0 ? 5 : 3;
    double widest = 0.0;
    for (int k = 0; k < ticks; ++k) {
        const double v = scale.lo + (scale.hi - scale.lo) * k / (ticks - 1);
        const double y = bar.top + bar.height * (1.0 - static_cast<double>(k) / (ticks - 1));
        cairo_move_to(cr, bar.left + bar.width, y);
        cairo_line_to(cr, bar.left + bar.width + 4.0, y);
        cairo_stroke(cr);
        const std::string s = number(std::abs(v) < 1e-12 * scale.hi ? 0.0 : v);
        text(cr, bar.left + bar.width + 7.0, y, s, 11.0, 0.0, 0.5);
        widest = std::max(widest, textWidth(cr, s, 11.0));
    }
    // The label along the bar, one rotated line per '\n'-separated part, shrunk to the bar's
    // height when longer.
    std::vector<std::string> lines;
    for (std::size_t from = 0;;) {
        const std::size_t to = label.find('\n', from);
        lines.push_back(label.substr(from, to == std::string::npos ? to : to - from));
        if (to == std::string::npos) break;
        from = to + 1;
    }
    double size = 12.0, longest = 0.0;
    for (const std::string& line : lines)
        longest = std::max(longest, textWidth(cr, line, size));
    if (longest > bar.height) size = std::max(6.0, size * bar.height / longest);
    for (std::size_t k = 0; k < lines.size(); ++k) {
        cairo_save(cr);
        cairo_translate(cr, bar.left + bar.width + 7.0 + widest + 8.0 + 1.4 * size * k,
                        bar.top + 0.5 * bar.height);
        cairo_rotate(cr, -0.5 * std::numbers::pi);
        text(cr, 0.0, 0.0, lines[k], size, 0.5, 0.0);
        cairo_restore(cr);
    }
}

void drawContactLegend(cairo_t* cr, const Rect& bar, double scale) {
    const double y0 = bar.top + bar.height + 18.0, x0 = bar.left - 6.0;
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    cairo_set_line_width(cr, std::max(0.5, kContactWidth * scale));
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x0 + 22.0, y0);
    cairo_stroke(cr);
    text(cr, x0 + 28.0, y0, "contact, F_n = <F_n>", 10.0, 0.0, 0.5);
    const double dash = std::max(2.0, kShellDash * scale);
    cairo_set_dash(cr, &dash, 1, 0.0);
    setColour(cr, kShellColour);
    cairo_set_line_width(cr, std::max(1.0, kShellWidth * scale));
    cairo_move_to(cr, x0, y0 + 18.0);
    cairo_line_to(cr, x0 + 22.0, y0 + 18.0);
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    text(cr, x0 + 28.0, y0 + 18.0, "attractive shell", 10.0, 0.0, 0.5);
}

void drawFigure(cairo_t* cr, const Figure& figure, const FigureLayout& layout) {
    cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
    cairo_paint(cr);
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    // Unhinted metrics: text widths scale with the font size (so a title shrunk to fit does fit)
    // and are the same on every surface.
    cairo_font_options_t* options = cairo_font_options_create();
    cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
    cairo_set_font_options(cr, options);
    cairo_font_options_destroy(options);
    for (std::size_t k = 0; k < figure.panels.size(); ++k)
        drawPanel(cr, figure.panels[k], layout.panels[k]);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    for (int c = 0; c < figure.columns && c < static_cast<int>(figure.column_titles.size()); ++c) {
        // A title wider than its column is shrunk to fit it and half the gaps beside it, so that
        // neighbouring titles keep half a gap between them.
        const PageTransform& t = layout.panels[static_cast<std::size_t>(c)];
        const std::string& title = figure.column_titles[static_cast<std::size_t>(c)];
        const double room = t.width() + 0.5 * kGap, wide = textWidth(cr, title, 13.0);
        const double size = wide > room ? std::max(6.0, 13.0 * room / wide) : 13.0;
        text(cr, t.left + 0.5 * t.width(), t.top - 0.5 * kTitleBand, title, size, 0.5, 0.5);
    }
    for (int r = 0; r < figure.rows; ++r) {
        const Panel& first = figure.panels[static_cast<std::size_t>(r * figure.columns)];
        const Rect& bar = layout.bars[static_cast<std::size_t>(r)];
        const std::string label =
            r < static_cast<int>(figure.row_labels.size()) ? figure.row_labels[r] : "";
        if (first.scale.field == Field::kSpecies)
            drawSpeciesLegend(cr, bar, layout.panels[static_cast<std::size_t>(r)].scale);
        else
            drawColourBar(cr, first.scale, bar, label);
        bool contacts = false;
        for (int c = 0; c < figure.columns; ++c)
            contacts = contacts ||
                       figure.panels[static_cast<std::size_t>(r * figure.columns + c)].contacts;
        if (contacts)
            drawContactLegend(cr, bar,
                              layout.panels[static_cast<std::size_t>(r * figure.columns)].scale);
    }
}

void check(cairo_status_t status, const std::string& what) {
    if (status != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error(what + ": " + cairo_status_to_string(status));
}

SurfacePtr imageSurface(const Figure& figure, const FigureLayout& layout) {
    SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, layout.width, layout.height),
                       &cairo_surface_destroy);
    check(cairo_surface_status(surface.get()), "cannot create an image");
    ContextPtr cr(cairo_create(surface.get()), &cairo_destroy);
    drawFigure(cr.get(), figure, layout);
    check(cairo_status(cr.get()), "drawing failed");
    cairo_surface_flush(surface.get());
    return surface;
}

std::string readAll(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

} // namespace

Raster rasterise(const Figure& figure, const FigureLayout& layout) {
    const SurfacePtr surface = imageSurface(figure, layout);
    Raster r;
    r.width = layout.width;
    r.height = layout.height;
    r.rgb.resize(3 * static_cast<std::size_t>(r.width) * r.height);
    const unsigned char* data = cairo_image_surface_get_data(surface.get());
    const int stride = cairo_image_surface_get_stride(surface.get());
    for (int y = 0; y < r.height; ++y)
        for (int x = 0; x < r.width; ++x) {
            // RGB24: one native-endian 32-bit word per pixel, 0x00RRGGBB.
            std::uint32_t w = 0;
            std::copy_n(data + static_cast<std::size_t>(y) * stride + 4 * x, 4,
                        reinterpret_cast<unsigned char*>(&w));
            const std::size_t k = 3 * (static_cast<std::size_t>(y) * r.width + x);
            r.rgb[k] = static_cast<std::uint8_t>(w >> 16);
            r.rgb[k + 1] = static_cast<std::uint8_t>(w >> 8);
            r.rgb[k + 2] = static_cast<std::uint8_t>(w);
        }
    return r;
}

std::optional<Format> formatOf(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png") return Format::kPng;
    if (ext == ".svg") return Format::kSvg;
    if (ext == ".pdf") return Format::kPdf;
    return std::nullopt;
}

bool writeFigure(const Figure& figure, const FigureLayout& layout, const std::string& path) {
    const std::optional<Format> format = formatOf(path);
    if (!format)
        throw std::invalid_argument(path + ": the extension names no format (.png, "
                                           ".svg or .pdf)");
    if (std::filesystem::is_directory(path))
        throw std::runtime_error(path + ": is a directory, not an output file");
    const std::string work = path + ".partial";
    // A failed rendering leaves no working copy behind.
    try {
        if (*format == Format::kPng) {
            const SurfacePtr surface = imageSurface(figure, layout);
            check(cairo_surface_write_to_png(surface.get(), work.c_str()), work + ": cannot write");
        } else {
            const double w = layout.width, h = layout.height;
            SurfacePtr surface(*format == Format::kSvg
                                   ? cairo_svg_surface_create(work.c_str(), w, h)
                                   : cairo_pdf_surface_create(work.c_str(), w, h),
                               &cairo_surface_destroy);
            check(cairo_surface_status(surface.get()), work + ": cannot write");
            // No creation date (cairo writes the clock's by default; an invalid date, here the
            // empty one, leaves it out), so that the same command writes the same bytes and a
            // repeated one finds its output up to date.
            if (*format == Format::kPdf)
                cairo_pdf_surface_set_metadata(surface.get(), CAIRO_PDF_METADATA_CREATE_DATE, "");
            {
                ContextPtr cr(cairo_create(surface.get()), &cairo_destroy);
                drawFigure(cr.get(), figure, layout);
                check(cairo_status(cr.get()), "drawing failed");
            }
            cairo_surface_finish(surface.get());
            check(cairo_surface_status(surface.get()), work + ": cannot write");
        }
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(work, ignored);
        throw;
    }
    if (std::filesystem::exists(path)) {
        const bool same = readAll(path) == readAll(work);
        std::filesystem::remove(work);
        if (same) return false;
        throw std::runtime_error(path + ": exists with other contents; refusing to overwrite "
                                        "(remove it or name another --out)");
    }
    std::filesystem::rename(work, path);
    return true;
}

std::string sequenceName(const std::string& pattern, std::size_t k) {
    std::size_t at = std::string::npos, end = 0;
    int digits = 0;
    for (std::size_t i = 0; i < pattern.size(); ++i) {
        if (pattern[i] != '%') continue;
        std::size_t j = i + 1;
        int width = 0;
        if (j < pattern.size() && pattern[j] == '0') {
            ++j;
            if (j < pattern.size() && pattern[j] >= '1' && pattern[j] <= '9')
                width = pattern[j++] - '0';
            else
                j = pattern.size(); // "%0" without a width: malformed
        }
        if (j >= pattern.size() || pattern[j] != 'd' || at != std::string::npos)
            throw std::invalid_argument(pattern + ": a sequence's name needs exactly one %d or "
                                                  "%0Nd (e.g. frame_%04d.png) and no other '%'");
        at = i;
        end = j + 1;
        digits = width;
        i = j;
    }
    if (at == std::string::npos)
        throw std::invalid_argument(pattern + ": a sequence's name needs exactly one %d or %0Nd "
                                              "(e.g. frame_%04d.png) and no other '%'");
    std::string n = std::to_string(k);
    if (static_cast<int>(n.size()) < digits) n.insert(0, digits - n.size(), '0');
    return pattern.substr(0, at) + n + pattern.substr(end);
}

} // namespace dem::render
