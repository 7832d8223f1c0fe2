#pragma once
// The front end every dem-* program shares: option parsing with Boost.Program_options, --help and
// --version, and one error style. A tool is a name, a synopsis, its options and a body.
//
// Exit codes: 0 success; 1 the work failed (unreadable file, a run that stopped on an error);
// 2 bad usage (an unknown option, a malformed value, a missing argument); a tool may return others
// of its own (dem-sim: 4 when --verify finds a difference, 128 + N after signal N).
// Every error is one line on standard error: "<tool>: error: <what>", naming the culprit.
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

namespace po = boost::program_options;

namespace dem::tool {

/// Bad usage: exit status 2.
class UsageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Tool {
    Tool(std::string name_, std::string synopsis_, std::string summary_)
        : name(std::move(name_)), synopsis(std::move(synopsis_)), summary(std::move(summary_)) {}
    std::string name;     ///< "dem-export"
    std::string synopsis; ///< "dem-export FILE.h5 [--frame K|last] ..."
    std::string summary;  ///< one line: what it does
    po::options_description options{"Options"};
    po::positional_options_description positional;
};

/// Parses the command line (adding --help and --version), prints help or version, else runs
/// `body` on the parsed options and returns its exit status. Exceptions become one-line errors:
/// UsageError and option errors exit 2, others 1.
int run(Tool& tool, int argc, char** argv, const std::function<int(po::variables_map&)>& body);

/// The message of an exception as one line (line breaks become spaces).
std::string oneLine(const std::string& message);
/// Prints "<tool>: error: <message>" as one line on standard error.
void printError(const std::string& tool, const std::string& message);
/// `START:END` in strain (--window of the analysis tools); UsageError unless START <= END.
std::pair<double, double> parseStrainWindow(const std::string& text);
/// A number for JSON output, or null for NaN (JSON has no NaN).
nlohmann::ordered_json jsonNumber(double v);
/// A new output file at `path`; an existing file is never replaced (throws naming it).
std::ofstream createOutput(const std::string& path);

} // namespace dem::tool
