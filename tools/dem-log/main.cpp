// dem-log: the event history of a run file, as text or JSON.
#include "libdem/format/run_file.hpp"

#include <boost/program_options.hpp>

#include <cstdio>
#include <iostream>

namespace po = boost::program_options;

int main(int argc, char** argv) {
    std::string file;
    bool json = false;
    po::options_description o("dem-log FILE.h5 [--json]");
    o.add_options()("help,h", "print this help")("file", po::value(&file),
                                                 "run file written by dem-sim")(
        "json", po::bool_switch(&json), "one JSON array of events instead of a table");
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
        dem::RunFileReader reader(file);
        const std::vector<dem::Event> events = reader.events();
        if (json) {
            std::cout << "[\n";
            for (std::size_t k = 0; k < events.size(); ++k) {
                const dem::Event& e = events[k];
                char time[64];
                std::snprintf(time, sizeof time, "%.17g", e.time);
                std::cout << "  {\"index\": " << k << ", \"step\": " << e.step
                          << ", \"time\": " << time << ", \"wall_clock\": \""
                          << dem::jsonEscape(e.wall_clock) << "\", \"kind\": \""
                          << dem::jsonEscape(e.kind)
                          << "\", \"detail\": " << (e.detail.empty() ? "{}" : e.detail) << "}"
                          << (k + 1 < events.size() ? "," : "") << "\n";
            }
            std::cout << "]\n";
        } else {
            std::printf("%-5s %-12s %-14s %-20s %-17s %s\n", "#", "step", "time",
                        "wall clock (UTC)", "event", "detail");
            for (std::size_t k = 0; k < events.size(); ++k) {
                const dem::Event& e = events[k];
                std::string detail = e.detail;
                if (detail.size() > 160) detail = detail.substr(0, 157) + "...";
                std::printf("%-5zu %-12lld %-14.6g %-20s %-17s %s\n", k,
                            static_cast<long long>(e.step), e.time, e.wall_clock.c_str(),
                            e.kind.c_str(), detail.c_str());
            }
        }
    } catch (const std::exception& e) {
        std::cerr << "dem-log: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
