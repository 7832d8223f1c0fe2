// dem-export: stored frames as text (CSV, a LAMMPS data file, or a LAMMPS dump of many frames).
#include "common/tool.hpp"

#include "libanalysis/export/frame_table.hpp"
#include "libanalysis/export/lammps_dump.hpp"
#include "libdem/format/lammps_data.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <utility>

namespace {

/// A frame index >= 0 from `text`; nullopt when it is not one.
std::optional<std::size_t> frameIndex(const std::string& text) {
    std::size_t used = 0;
    long long v = -1;
    try {
        v = std::stoll(text, &used);
    } catch (const std::exception&) {
        return std::nullopt;
    }
    if (used != text.size() || v < 0 || text.front() == '+') return std::nullopt;
    return static_cast<std::size_t>(v);
}

/// `--frames A:B` as the half-open index range [A, B) of a file of `count` frames: A defaults to
/// 0, B to `count`. Malformed text or A >= B is a UsageError; B > count (the file's fault, as
/// --frame K beyond the last) a std::runtime_error.
std::pair<std::size_t, std::size_t> frameRange(const std::string& text, std::size_t count,
                                               const std::string& file) {
    const auto colon = text.find(':');
    const std::string a = colon == std::string::npos ? text : text.substr(0, colon);
    const std::string b = colon == std::string::npos ? "" : text.substr(colon + 1);
    const auto from = a.empty() ? std::optional<std::size_t>(0) : frameIndex(a);
    const auto to = b.empty() ? std::optional<std::size_t>(count) : frameIndex(b);
    if (colon == std::string::npos || !from || !to)
        throw dem::tool::UsageError("--frames '" + text +
                                    "': give A:B, frame indices A (first, included) to B "
                                    "(excluded); either may be left out");
    if (*from >= *to)
        throw dem::tool::UsageError("--frames '" + text + "': need A < B (B is excluded)");
    if (*to > count)
        throw std::runtime_error("--frames '" + text + "': " + file + " holds " +
                                 std::to_string(count) + " frames (indices 0 to " +
                                 std::to_string(count - 1) +
                                 "); need A < B <= " + std::to_string(count));
    return {*from, *to};
}

/// The dump of frames [from, to) to standard output, or to `path` through a working copy that is
/// renamed only when every frame is written (a failure leaves no half dump under the name).
void writeDump(const dem::RunFileReader& reader, std::size_t from, std::size_t to,
               const std::string& path) {
    if (path.empty()) {
        for (std::size_t k = from; k < to; ++k)
            dem::analysis::writeLammpsDumpFrame(stdout, reader.frame(k));
        if (std::fflush(stdout) != 0) throw std::runtime_error("writing the output failed");
        return;
    }
    if (std::filesystem::exists(path))
        throw std::runtime_error(path + ": exists; refusing to overwrite");
    const std::string work = path + ".partial";
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> out(std::fopen(work.c_str(), "wb"),
                                                        &std::fclose);
    if (!out) throw std::runtime_error(work + ": cannot write");
    try {
        for (std::size_t k = from; k < to; ++k)
            dem::analysis::writeLammpsDumpFrame(out.get(), reader.frame(k));
        if (std::fclose(out.release()) != 0) throw std::runtime_error(work + ": cannot write");
    } catch (...) {
        out.reset();
        std::filesystem::remove(work);
        throw;
    }
    std::filesystem::rename(work, path);
}

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{"dem-export",
                      "dem-export FILE.h5 [--frame K|last] [--format csv|lammps-data|lammps-dump] "
                      "[--frames A:B] [--out PATH]",
                      "Stored frames of a run file as a CSV table or a LAMMPS data file (one "
                      "frame), or a LAMMPS text dump (many frames)."};
    std::string file, frame_arg = "last", format = "csv", frames_arg, out_path;
    t.options.add_options()("file", po::value(&file), "run file written by dem-sim")(
        "frame", po::value(&frame_arg)->default_value(frame_arg),
        "frame index (0 = first) or 'last'")(
        "format", po::value(&format)->default_value(format),
        "csv: id,type,diameter,x,y,vx,vy,omega,fx,fy,torque,pressure; lammps-data: atom_style "
        "sphere data file; lammps-dump: a text dump, one block per frame, columns id type radius "
        "x y z vx vy omegaz fx fy tqz pressure")(
        "frames", po::value(&frames_arg),
        "lammps-dump: frame indices A:B, A included, B excluded (default: every frame; --frame K "
        "gives one)")("out", po::value(&out_path),
                      "write here instead of standard output (never overwrites)");
    t.positional.add("file", 1);
    return dem::tool::run(t, argc, argv, [&](po::variables_map& vm) {
        if (file.empty()) throw dem::tool::UsageError("no run file given");
        if (format != "csv" && format != "lammps-data" && format != "lammps-dump")
            throw dem::tool::UsageError("--format '" + format +
                                        "': use csv, lammps-data or lammps-dump");
        const bool frame_given = !vm["frame"].defaulted();
        if (!frames_arg.empty() && format != "lammps-dump")
            throw dem::tool::UsageError("--frames is for --format lammps-dump (" + format +
                                        " holds one frame: --frame K)");
        if (!frames_arg.empty() && frame_given)
            throw dem::tool::UsageError("give --frame K or --frames A:B, not both");
        std::optional<std::size_t> index;
        if (frame_arg != "last") {
            index = frameIndex(frame_arg);
            if (!index)
                throw dem::tool::UsageError("--frame '" + frame_arg +
                                            "': give a frame index >= 0 or 'last'");
        }
        dem::RunFileReader reader(file);
        const std::size_t count = reader.frameCount();
        if (count == 0) throw std::runtime_error(file + ": holds no frames");
        if (index && *index >= count)
            throw std::runtime_error(file + ": holds " + std::to_string(count) +
                                     " frames; --frame " + frame_arg + " is not one of them");
        const std::size_t k = index ? *index : count - 1;
        if (format == "lammps-dump") {
            const auto [from, to] = !frames_arg.empty() ? frameRange(frames_arg, count, file)
                                    : frame_given       ? std::pair{k, k + 1}
                                                  : std::pair<std::size_t, std::size_t>{0, count};
            writeDump(reader, from, to, out_path);
            return 0;
        }
        const dem::Frame fr = reader.frame(k);
        std::ofstream file_out;
        if (!out_path.empty()) file_out = dem::tool::createOutput(out_path);
        std::ostream& out = out_path.empty() ? std::cout : file_out;
        if (format == "csv")
            dem::analysis::writeFrameCsv(out, fr);
        else
            dem::writeLammpsData(out, fr.particles, fr.xlo, fr.ylo, fr.lx, fr.ly, fr.offset,
                                 "dem2d frame " + std::to_string(k) + " (step " +
                                     std::to_string(fr.step) + ") of " + file);
        out.flush();
        if (!out) throw std::runtime_error("writing the output failed");
        return 0;
    });
}
