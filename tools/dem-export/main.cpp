// dem-export: one stored frame as text (CSV or a LAMMPS data file).
#include "common/tool.hpp"

#include "libanalysis/export/frame_table.hpp"
#include "libdem/format/lammps_data.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <fstream>
#include <iostream>

int main(int argc, char** argv) {
    dem::tool::Tool t{"dem-export",
                      "dem-export FILE.h5 [--frame K|last] [--format csv|lammps-data] [--out PATH]",
                      "One stored frame of a run file as a CSV table or a LAMMPS data file."};
    std::string file, frame_arg = "last", format = "csv", out_path;
    t.options.add_options()("file", po::value(&file), "run file written by dem-sim")(
        "frame", po::value(&frame_arg)->default_value(frame_arg),
        "frame index (0 = first) or 'last'")(
        "format", po::value(&format)->default_value(format),
        "csv: id,type,diameter,x,y,vx,vy,omega,fx,fy,torque,pressure; lammps-data: atom_style "
        "sphere data file")("out", po::value(&out_path),
                            "write here instead of standard output (never overwrites)");
    t.positional.add("file", 1);
    return dem::tool::run(t, argc, argv, [&](po::variables_map&) {
        if (file.empty()) throw dem::tool::UsageError("no run file given");
        if (format != "csv" && format != "lammps-data")
            throw dem::tool::UsageError("--format '" + format + "': use csv or lammps-data");
        std::size_t used = 0;
        long long index = -1;
        if (frame_arg != "last") {
            try {
                index = std::stoll(frame_arg, &used);
            } catch (const std::exception&) {
            }
            if (used != frame_arg.size() || index < 0)
                throw dem::tool::UsageError("--frame '" + frame_arg +
                                            "': give a frame index >= 0 or 'last'");
        }
        dem::RunFileReader reader(file);
        if (reader.frameCount() == 0) throw std::runtime_error(file + ": holds no frames");
        const std::size_t k = index < 0 ? reader.frameCount() - 1 : static_cast<std::size_t>(index);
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
