#include "common/run_file_tool.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <tuple>

namespace dem::tool {

void addRunFileOptions(Tool& tool, RunFileArguments& args, const std::string& csv_help) {
    tool.options.add_options()("files", po::value(&args.files)->multitoken(),
                               "run files written by dem-sim")(
        "window", po::value(&args.window),
        "strain window START:END (default: each run's window-start:window-end)")(
        "csv", po::bool_switch(&args.csv), csv_help.c_str())(
        "out", po::value(&args.out),
        "write the output to this file (never replacing another: an identical file is left as "
        "it is, a different one is refused)");
    tool.positional.add("files", -1);
}

void checkRunFileArguments(const RunFileArguments& args) {
    if (args.files.empty()) throw UsageError("no run file given");
    if (!args.window.empty()) (void)parseStrainWindow(args.window);
}

OpenedRun openRun(const std::string& path, const std::string& window) {
    if (path.size() > 8 && path.compare(path.size() - 8, 8, ".partial") == 0)
        throw std::runtime_error(path + ": is a writer's working copy, not a committed run file "
                                        "(read the file without .partial)");
    OpenedRun run{RunFileReader(path), {}, 0.0, 0.0};
    if (!run.file.hasRun())
        throw std::runtime_error(path + ": holds an unfinished preparation and no run yet");
    run.parameters = run.file.checkpoint(run.file.checkpointCount() - 1).parameters;
    run.from = run.parameters.window_start;
    run.to = run.parameters.window_end;
    if (!window.empty()) std::tie(run.from, run.to) = parseStrainWindow(window);
    return run;
}

void requirePairs(const OpenedRun& run, const std::string& path, const std::string& what) {
    if (run.file.hasPairs()) return;
    const SchemaVersion v = run.file.version();
    throw std::runtime_error(path + ": its frames have no pairs (schema " +
                             std::to_string(v.major) + "." + std::to_string(v.minor) +
                             "; frames carry them from 1.5 on), which " + what + " needs");
}

Output::Output(std::string path) : path_(std::move(path)) {
    if (path_.empty()) return;
    if (std::filesystem::is_directory(path_))
        throw std::runtime_error(path_ + ": is a directory, not an output file");
    buffer_.precision(std::cout.precision());
    saved_ = std::cout.rdbuf(buffer_.rdbuf());
}

Output::~Output() {
    if (saved_) std::cout.rdbuf(saved_);
}

void Output::commit() {
    if (!saved_) return;
    std::cout.rdbuf(saved_);
    saved_ = nullptr;
    const std::string text = buffer_.str();
    if (std::filesystem::exists(path_)) {
        std::ifstream in(path_, std::ios::binary);
        const std::string old((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
        if (old == text) {
            std::cerr << path_ << ": up to date (an identical output exists)\n";
            return;
        }
        throw std::runtime_error(path_ + ": exists with other contents; refusing to overwrite "
                                         "(remove it or name another --out)");
    }
    const std::string work = path_ + ".partial";
    {
        std::ofstream out(work, std::ios::binary);
        if (!(out << text) || !out.flush()) throw std::runtime_error(work + ": cannot write");
    }
    std::filesystem::rename(work, path_);
}

} // namespace dem::tool
