// dem-render: snapshots of stored frames, drawn with cairo to PNG, SVG or PDF: the disks at true
// scale in the periodic cell with their periodic and Lees-Edwards images, coloured by a field on a
// colour bar, optionally with the contact network; the paper's snapshot figure (--panel) and
// numbered PNG sequences for movies (--frames).
#include "common/run_file_tool.hpp"
#include "dem-render/render.hpp"

#include "libdem/format/run_file_reader.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace render = dem::render;
using dem::tool::UsageError;

std::string formatted(const char* format, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

/// "phi = 0.8, a = 0.001, rate = 0.01": the run's parameters at its end.
std::string runTitle(const dem::RunParameters& p) {
    return "\u03c6 = " + formatted("%g", p.phi) + ", a = " + formatted("%g", p.contact.attraction) +
           ", rate = " + formatted("%g", p.shear_rate);
}

/// The colour bar's label: the scaled quantity and, where one number applies to the whole bar, on
/// a second line the divisor with its unit ("max p_rms = ..." for a sequence's shared scale).
std::string barLabel(const render::FieldScale& s, bool with_divisor, bool maximum) {
    std::string label = render::fieldLabel(s.field);
    if (!with_divisor || s.field == render::Field::kSpecies) return label;
    label += '\n';
    if (s.field == render::Field::kPressure || s.field == render::Field::kTorque) {
        if (maximum) label += "max ";
        label += s.field == render::Field::kPressure ? "p_rms" : "\u03c4_rms";
        label += " = ";
        label += formatted("%.3g", s.divisor);
    } else {
        label += "rate = ";
        label += formatted("%.3g", 2.0 * std::abs(s.divisor));
    }
    label += ' ';
    label += render::divisorUnit(s.field);
    return label;
}

/// --frame K|last: the index, or -1 for the last.
long long parseFrameIndex(const std::string& text, const std::string& option) {
    if (text == "last") return -1;
    std::size_t used = 0;
    long long k = -1;
    try {
        k = std::stoll(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || k < 0)
        throw UsageError(option + " '" + text + "': give a frame index >= 0 or 'last'");
    return k;
}

/// Frame index `k` (-1: the last) of the file, or an error saying how many there are.
std::size_t resolveFrame(const dem::RunFileReader& file, long long k) {
    const std::size_t n = file.frameCount();
    if (n == 0) throw std::runtime_error(file.path() + ": holds no frames");
    if (k < 0) return n - 1;
    if (static_cast<std::size_t>(k) >= n)
        throw std::runtime_error(file.path() + ": has no frame " + std::to_string(k) +
                                 ": it holds " + std::to_string(n) + " frames (0 to " +
                                 std::to_string(n - 1) + ")");
    return static_cast<std::size_t>(k);
}

/// The frame's own divisor, with the file and frame named when there is none.
double divisorOf(render::Field field, const dem::Frame& frame, const std::string& path,
                 std::size_t k) {
    try {
        return render::frameDivisor(field, frame);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(path + ": frame " + std::to_string(k) + ": " + e.what());
    }
}

/// What --info prints of a written figure.
nlohmann::ordered_json describe(const std::string& out, bool written, const render::Figure& fig,
                                const render::FigureLayout& layout,
                                const std::vector<std::string>& files,
                                const std::vector<std::size_t>& frames) {
    nlohmann::ordered_json panels = nlohmann::ordered_json::array();
    for (std::size_t k = 0; k < fig.panels.size(); ++k) {
        const render::Panel& p = fig.panels[k];
        const render::PageTransform& t = layout.panels[k];
        const std::size_t column = k % static_cast<std::size_t>(fig.columns);
        panels.push_back({{"row", k / static_cast<std::size_t>(fig.columns)},
                          {"column", column},
                          {"file", files[column]},
                          {"frame", frames[column]},
                          {"step", p.frame->step},
                          {"field", render::fieldName(p.scale.field)},
                          {"cell", {{"left", t.left}, {"top", t.top}, {"scale", t.scale}}},
                          {"box",
                           {{"xlo", t.cell.xlo},
                            {"ylo", t.cell.ylo},
                            {"lx", t.cell.lx},
                            {"ly", t.cell.ly},
                            {"offset", t.cell.offset}}},
                          {"divisor", p.scale.divisor},
                          {"range", {p.scale.lo, p.scale.hi}},
                          {"colormap", p.scale.field == render::Field::kSpecies
                                           ? std::string("species")
                                           : std::string(render::colourMapName(
                                                 render::colourMapOf(p.scale.field)))},
                          {"contacts", p.contacts}});
    }
    return {{"out", out},
            {"written", written},
            {"width", layout.width},
            {"height", layout.height},
            {"panels", panels}};
}

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{
        "dem-render",
        "dem-render RUN.h5 --out FILE.png|svg|pdf [--frame K|last] [--field NAME] [--contacts]\n"
        "       dem-render RUN.h5 --frames A:B --out frame_%04d.png [--field NAME]\n"
        "       dem-render --panel RUN1.h5 RUN2.h5 ... --out FIGURE.pdf [--frame K|last]",
        "Snapshots of stored frames: the disks at true scale in the periodic cell with their "
        "periodic and Lees-Edwards images, coloured by p_i/p_rms, tau_i/tau_rms or "
        "omega_i/(-rate/2) (RdBu_r, centred at zero), |omega_i|/(rate/2) (viridis) or the "
        "species, with a colour bar; optionally the contact network. --panel draws the paper's "
        "snapshot figure (rows pressure, torque, spin; one column per run)."};
    std::vector<std::string> files;
    std::string frame_arg = "last", frames_arg, field_arg = "pressure", out;
    bool panel = false, contacts = false, info = false;
    double range = 0.0, spin_range = 0.0, size = 800.0;
    t.options.add_options()("files", po::value(&files)->multitoken(),
                            "run files written by dem-sim (one; several with --panel)")(
        "out", po::value(&out),
        "the picture; its extension names the format: .png, .svg or .pdf. Never replaced: an "
        "identical file is left as it is, a different one refused. With --frames it holds one "
        "%d or %0Nd, filled with each frame's index")(
        "frame", po::value(&frame_arg)->default_value(frame_arg),
        "frame index (0 = first) or 'last'")(
        "frames", po::value(&frames_arg),
        "A:B: frames A to B (both included; B may be 'last'), one picture each, for a movie; "
        "pressure and torque share one scale, the largest rms over these frames")(
        "field", po::value(&field_arg)->default_value(field_arg),
        ("colour by: " + render::fieldNames()).c_str())(
        "panel", po::bool_switch(&panel),
        "the paper's snapshot figure: rows pressure, torque, spin, one column per run file, "
        "each titled by its (phi, a, rate)")(
        "contacts", po::bool_switch(&contacts),
        "draw the contact network from the frame's pairs (schema 1.5 on): contacts as black "
        "lines of width 0.1 d0 x F_n/<F_n>, attractive-shell pairs as dashed green lines")(
        "range", po::value(&range),
        "the colour bar of pressure and torque spans [-R, R] in units of the rms (default 3)")(
        "spin-range", po::value(&spin_range),
        "the colour bar of spin spans [-R, R] in units of rate/2, and of spin-magnitude [0, R] "
        "(default 10)")("size", po::value(&size)->default_value(size),
                        "the larger side of each cell in pixels (PNG) or points (SVG, PDF)")(
        "info", po::bool_switch(&info),
        "print a JSON description of each picture: its size, each cell's position and scale "
        "on the page (world (x, y) is page (left + (x - xlo) scale, top + (ylo + ly - y) "
        "scale)), the box, the divisor, the bar's range and the colour map");
    t.positional.add("files", -1);
    return dem::tool::run(t, argc, argv, [&](po::variables_map& vm) {
        if (files.empty()) throw UsageError("no run file given");
        if (out.empty()) throw UsageError("no --out given (FILE.png, FILE.svg or FILE.pdf)");
        if (!render::formatOf(out))
            throw UsageError("--out '" + out +
                             "': the extension names the format: use .png, .svg or .pdf");
        if (!panel && files.size() > 1)
            throw UsageError("one run file, or several with --panel (" +
                             std::to_string(files.size()) + " given)");
        const std::optional<render::Field> parsed = render::parseField(field_arg);
        if (!parsed)
            throw UsageError("--field '" + field_arg + "': use one of " + render::fieldNames());
        if (panel && !vm["field"].defaulted())
            throw UsageError("--panel draws pressure, torque and spin; --field does not apply");
        const bool sequence = vm.count("frames") > 0;
        if (sequence && (panel || !vm["frame"].defaulted()))
            throw UsageError("--frames draws a sequence of one run; it goes with neither --frame "
                             "nor --panel");
        if (vm.count("range") && !(range > 0.0 && std::isfinite(range)))
            throw UsageError("--range " + formatted("%g", range) + ": must be positive");
        if (vm.count("spin-range") && !(spin_range > 0.0 && std::isfinite(spin_range)))
            throw UsageError("--spin-range " + formatted("%g", spin_range) + ": must be positive");
        if (!(size >= 16.0 && size <= 20000.0))
            throw UsageError("--size " + formatted("%g", size) + ": must lie between 16 and 20000");
        const auto rangeOf = [&](render::Field f) {
            const bool spin = f == render::Field::kSpin || f == render::Field::kSpinMagnitude;
            const double given = spin ? spin_range : range;
            return given > 0.0 ? given : render::defaultRange(f);
        };
        long long first = -1, last = -1;
        if (sequence) {
            const auto colon = frames_arg.find(':');
            if (colon == std::string::npos)
                throw UsageError("--frames '" + frames_arg + "': give A:B (frame indices)");
            first = parseFrameIndex(frames_arg.substr(0, colon), "--frames");
            last = parseFrameIndex(frames_arg.substr(colon + 1), "--frames");
            if (first < 0) throw UsageError("--frames '" + frames_arg + "': A is an index");
            if (last >= 0 && last < first)
                throw UsageError("--frames '" + frames_arg + "': A must not exceed B");
            try {
                (void)render::sequenceName(out, 0);
            } catch (const std::invalid_argument& e) {
                throw UsageError(std::string("--out ") + e.what());
            }
        }
        const long long frame_index = parseFrameIndex(frame_arg, "--frame");

        nlohmann::ordered_json described = nlohmann::ordered_json::array();
        const auto write = [&](const render::Figure& fig, const std::string& path,
                               const std::vector<std::string>& paths,
                               const std::vector<std::size_t>& ks) {
            const render::FigureLayout layout = render::layoutFigure(fig);
            const bool written = render::writeFigure(fig, layout, path);
            if (!written) std::cerr << path << ": up to date (an identical output exists)\n";
            if (info) described.push_back(describe(path, written, fig, layout, paths, ks));
        };

        std::vector<dem::tool::OpenedRun> runs;
        for (const std::string& path : files) {
            runs.push_back(dem::tool::openRun(path, ""));
            if (contacts) dem::tool::requirePairs(runs.back(), path, "--contacts");
        }

        if (panel) {
            const render::Field rows[] = {render::Field::kPressure, render::Field::kTorque,
                                          render::Field::kSpin};
            std::vector<dem::Frame> frames;
            std::vector<std::size_t> ks;
            for (const dem::tool::OpenedRun& run : runs) {
                ks.push_back(resolveFrame(run.file, frame_index));
                frames.push_back(run.file.frame(ks.back()));
            }
            render::Figure fig;
            fig.rows = 3;
            fig.columns = static_cast<int>(runs.size());
            fig.size = size;
            for (const render::Field f : rows) {
                for (std::size_t c = 0; c < runs.size(); ++c)
                    fig.panels.push_back(
                        {&frames[c],
                         render::fieldScale(f, divisorOf(f, frames[c], files[c], ks[c]),
                                            rangeOf(f)),
                         contacts});
                // Each run has its own rms: the label names the scaled quantity alone.
                fig.row_labels.push_back(barLabel(fig.panels.back().scale, false, false));
            }
            for (const dem::tool::OpenedRun& run : runs)
                fig.column_titles.push_back(runTitle(run.parameters));
            write(fig, out, files, ks);
        } else {
            const render::Field field = *parsed;
            const dem::tool::OpenedRun& run = runs.front();
            const std::string& path = files.front();
            std::vector<std::size_t> ks;
            if (sequence) {
                const std::size_t a = resolveFrame(run.file, first);
                const std::size_t b = resolveFrame(run.file, last);
                for (std::size_t k = a; k <= b; ++k)
                    ks.push_back(k);
            } else {
                ks.push_back(resolveFrame(run.file, frame_index));
            }
            // One scale for a whole sequence: pressure and torque by the largest rms of its
            // frames (a first pass), the spins by each frame's rate (constant unless the run
            // changed it).
            const bool shared =
                sequence && (field == render::Field::kPressure || field == render::Field::kTorque);
            double largest = 0.0;
            if (shared)
                for (std::size_t k : ks)
                    largest = std::max(largest, divisorOf(field, run.file.frame(k), path, k));
            for (std::size_t k : ks) {
                const dem::Frame frame = run.file.frame(k);
                render::Figure fig;
                fig.size = size;
                const double divisor = shared ? largest : divisorOf(field, frame, path, k);
                fig.panels.push_back(
                    {&frame, render::fieldScale(field, divisor, rangeOf(field)), contacts});
                fig.row_labels.push_back(barLabel(fig.panels.back().scale, true, shared));
                fig.column_titles.push_back(runTitle(run.parameters) + ", frame " +
                                            std::to_string(k) + " (step " +
                                            std::to_string(frame.step) + ")");
                write(fig, sequence ? render::sequenceName(out, k) : out, {path}, {k});
            }
        }
        if (info) std::cout << described.dump(1) << "\n";
        return 0;
    });
}
