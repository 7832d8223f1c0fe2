// dem-stats: the window statistics of one or more run files, with standard errors by blocking.
#include "common/run_file_tool.hpp"

#include "libanalysis/stats/frame_observables.hpp"
#include "libanalysis/stats/window_statistics.hpp"
#include "libdem/format/json_text.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

int main(int argc, char** argv) {
    dem::tool::Tool t{
        "dem-stats", "dem-stats RUN.h5 [RUN.h5 ...] [--window A:B] [--csv]",
        "The mean of every observable over a strain window, with its standard error by blocking "
        "(Flyvbjerg-Petersen) and the number of independent blocks, one record per run file; "
        "from the in-run samples, or recomputed from the stored frames and their pairs."};
    dem::tool::RunFileArguments args;
    dem::tool::addRunFileOptions(t, args, "one CSV row per file instead of JSON");
    bool from_frames = false;
    t.options.add_options()("from-frames", po::bool_switch(&from_frames),
                            "recompute every observable from the frames of the window and their "
                            "pairs (schema 1.5) instead of reading the in-run samples");
    const std::vector<std::string>& files = args.files;
    const bool& csv = args.csv;
    return dem::tool::run(t, argc, argv, [&](po::variables_map&) {
        dem::tool::checkRunFileArguments(args);
        dem::tool::Output output(args.out);
        dem::Json records = dem::Json::array();
        std::vector<dem::analysis::WindowStatistics> all;
        std::vector<dem::RunParameters> parameters;
        for (const std::string& path : files) {
            const dem::tool::OpenedRun run = dem::tool::openRun(path, args.window);
            const dem::RunParameters& p = run.parameters;
            const double from = run.from, to = run.to;
            const dem::RunFileReader& file = run.file;
            if (from_frames) dem::tool::requirePairs(run, path, "--from-frames");
            const auto w =
                from_frames ? dem::analysis::frameWindowStatistics(file, from, to, p.profile_bins)
                            : dem::analysis::windowStatistics(file, from, to);
            if (w.samples == 0) {
                char m[320];
                std::snprintf(m, sizeof m,
                              ": no %s in the window %g <= strain <= %g (its samples span "
                              "strain %g to %g%s)",
                              from_frames ? "frame" : "sample", from, to, w.run_first, w.run_last,
                              from_frames ? "; frame-strain puts frames in the window" : "");
                throw std::runtime_error(path + m);
            }
            all.push_back(w);
            parameters.push_back(p);
        }
        if (csv) {
            std::cout << "file,source,window_start,window_end,samples";
            for (const dem::NamedParameter& key : dem::physicsParameters(parameters.front()))
                std::cout << ',' << key.name;
            for (const auto& o : all.front().observables)
                std::cout << ',' << o.name << ',' << o.name << "_error," << o.name << "_blocks";
            std::cout << '\n';
            std::cout.precision(std::numeric_limits<double>::max_digits10);
            for (std::size_t k = 0; k < all.size(); ++k) {
                std::cout << files[k] << ',' << (from_frames ? "frames" : "samples") << ','
                          << all[k].from << ',' << all[k].to << ',' << all[k].samples;
                for (const dem::NamedParameter& key : dem::physicsParameters(parameters[k]))
                    std::visit([](const auto& v) { std::cout << ',' << v; }, key.value);
                for (const auto& o : all[k].observables)
                    std::cout << ',' << o.estimate.mean << ',' << o.estimate.error << ','
                              << o.estimate.blocks;
                std::cout << '\n';
            }
            output.commit();
            return 0;
        }
        for (std::size_t k = 0; k < all.size(); ++k) {
            const auto& w = all[k];
            dem::Json obs = dem::Json::object();
            for (const auto& o : w.observables)
                obs[o.name] = {{"mean", dem::tool::jsonNumber(o.estimate.mean)},
                               {"error", dem::tool::jsonNumber(o.estimate.error)},
                               {"samples", o.estimate.samples},
                               {"blocks", o.estimate.blocks},
                               {"block_size", o.estimate.block_size},
                               {"plateau", o.estimate.plateau}};
            dem::Json keys = dem::Json::object();
            for (const dem::NamedParameter& key : dem::physicsParameters(parameters[k]))
                std::visit([&](const auto& v) { keys[key.name] = v; }, key.value);
            records.push_back({{"file", files[k]},
                               {"source", from_frames ? "frames" : "samples"},
                               {"window", {w.from, w.to}},
                               {"samples", w.samples},
                               {"sampled_strain", {w.first, w.last}},
                               {"parameters", keys},
                               {"observables", obs}});
        }
        std::cout << records.dump(2, ' ', false, dem::Json::error_handler_t::replace) << "\n";
        output.commit();
        return 0;
    });
}
