#pragma once
// What the analysis tools (dem-stats, dem-dist) share beyond the front end: their common options
// (run files, --window, --csv) and the opening of a run file with its window.
#include "common/tool.hpp"

#include "libdem/core/run_parameters.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace dem::tool {

struct RunFileArguments {
    std::vector<std::string> files;
    std::string window;
    bool csv = false;
    std::string out; ///< --out FILE; empty: standard output
};
/// Adds the positional run files, --window START:END, --csv (`csv_help` says what it gives) and
/// --out FILE.
void addRunFileOptions(Tool& tool, RunFileArguments& args, const std::string& csv_help);

/// Where a tool's output goes: standard output, or with --out the file, written only when the tool
/// has finished (commit()). An existing file is never replaced: one with the very bytes the tool
/// would write is left as it is (a repeated command is a no-op), any other refuses the output.
/// While it lives, std::cout writes into its buffer; an exception before commit() writes nothing.
class Output {
public:
    explicit Output(std::string path);
    ~Output();
    Output(const Output&) = delete;
    Output& operator=(const Output&) = delete;
    /// Throws std::runtime_error naming the file when it exists with other contents.
    void commit();

private:
    std::string path_;
    std::ostringstream buffer_;
    std::streambuf* saved_ = nullptr;
};

/// UsageError without a run file or with a malformed --window, before any file is read.
void checkRunFileArguments(const RunFileArguments& args);

/// A committed run file whose run has begun, the parameters in force at its end (a restart may
/// have moved the window) and the window to analyse: `window` if given, else the run's own.
struct OpenedRun {
    RunFileReader file;
    RunParameters parameters;
    double from = 0.0, to = 0.0;
};
/// Refuses, naming the file, a writer's working copy (.partial) and a file whose preparation has
/// not finished; a malformed window is a UsageError.
OpenedRun openRun(const std::string& path, const std::string& window);
/// Refuses a file whose frames carry no pairs (before schema 1.5), naming it, its version and
/// `what` needs them.
void requirePairs(const OpenedRun& run, const std::string& path, const std::string& what);

} // namespace dem::tool
