// dem-log: the event history of a run file, as text or JSON.
#include "common/tool.hpp"

#include "libdem/format/json_text.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cstdio>
#include <iostream>

int main(int argc, char** argv) {
    dem::tool::Tool t{"dem-log", "dem-log FILE.h5 [--json]",
                      "The event history of a run file: creation, preparation, checkpoints, "
                      "snapshots, restarts, parameter changes and stops."};
    std::string file;
    bool json = false;
    t.options.add_options()("file", po::value(&file), "run file written by dem-sim")(
        "json", po::bool_switch(&json),
        "one JSON array of events {index, step, time, wall_clock, kind, detail}");
    t.positional.add("file", 1);
    return dem::tool::run(t, argc, argv, [&](po::variables_map&) {
        if (file.empty()) throw dem::tool::UsageError("no run file given");
        dem::RunFileReader reader(file);
        const std::vector<dem::Event> events = reader.events();
        if (json) {
            dem::Json out = dem::Json::array();
            for (std::size_t k = 0; k < events.size(); ++k) {
                const dem::Event& e = events[k];
                // A detail is stored as JSON text; one that does not parse (a damaged file, or
                // a file whose writer cut a long detail) is given as the text it is.
                dem::Json detail =
                    dem::Json::parse(e.detail.empty() ? "{}" : e.detail, nullptr, false);
                if (detail.is_discarded()) detail = e.detail;
                out.push_back({{"index", k},
                               {"step", e.step},
                               {"time", e.time},
                               {"wall_clock", e.wall_clock},
                               {"kind", e.kind},
                               {"detail", detail}});
            }
            // One event a line, so that the output also reads well with grep and tail.
            std::cout << "[\n";
            for (std::size_t k = 0; k < out.size(); ++k)
                std::cout << "  " << dem::jsonText(out[k]) << (k + 1 < out.size() ? "," : "")
                          << "\n";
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
        return 0;
    });
}
