// dem-export: one stored frame as text (CSV or a LAMMPS data file).
#include "libanalysis/export/frame_table.hpp"
#include "libdem/format/lammps_data.hpp"
#include "libdem/format/run_file.hpp"

#include <boost/program_options.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
    std::string file, frame_arg = "last", format = "csv", out_path;
    po::options_description o(
        "dem-export FILE.h5 [--frame K|last] [--format csv|lammps-data] [--out PATH]");
    o.add_options()("help,h", "print this help")("file", po::value(&file),
                                                 "run file written by dem-sim")(
        "frame", po::value(&frame_arg)->default_value(frame_arg),
        "frame index (0 = first) or 'last'")(
        "format", po::value(&format)->default_value(format),
        "csv: id,type,diameter,x,y,vx,vy,omega,fx,fy,torque,pressure; lammps-data: atom_style "
        "sphere data file")("out", po::value(&out_path),
                            "write here instead of standard output (never overwrites)");
    po::positional_options_description pos;
    pos.add("file", 1);
    try {
        po::variables_map vm;
        po::store(po::command_line_parser(argc, argv).options(o).positional(pos).run(), vm);
        po::notify(vm);
        if (vm.count("help")) {
            std::cout << o << "\n";
            return 0;
        }
        if (file.empty()) throw std::runtime_error("no run file given");
        if (format != "csv" && format != "lammps-data")
            throw std::runtime_error("--format '" + format + "': use csv or lammps-data");
        dem::RunFileReader reader(file);
        if (reader.frameCount() == 0) throw std::runtime_error(file + ": holds no frames");
        std::size_t k = reader.frameCount() - 1;
        if (frame_arg != "last") {
            std::size_t used = 0;
            long long v = -1;
            try {
                v = std::stoll(frame_arg, &used);
            } catch (const std::exception&) {
            }
            if (used != frame_arg.size() || v < 0)
                throw std::runtime_error("--frame '" + frame_arg +
                                         "': give a frame index >= 0 or 'last'");
            k = static_cast<std::size_t>(v);
        }
        const dem::Frame fr = reader.frame(k);
        std::ofstream file_out;
        if (!out_path.empty()) {
            if (std::filesystem::exists(out_path))
                throw std::runtime_error(out_path + ": exists; refusing to overwrite");
            file_out.open(out_path);
            if (!file_out) throw std::runtime_error(out_path + ": cannot write");
        }
        std::ostream& out = out_path.empty() ? std::cout : file_out;
        if (format == "csv")
            dem::analysis::writeFrameCsv(out, fr);
        else
            dem::writeLammpsData(out, fr.particles, fr.xlo, fr.ylo, fr.lx, fr.ly, fr.offset,
                                 "dem2d frame " + std::to_string(k) + " (step " +
                                     std::to_string(fr.step) + ") of " + file);
        out.flush();
        if (!out) throw std::runtime_error("writing the output failed");
    } catch (const std::exception& e) {
        std::cerr << "dem-export: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
