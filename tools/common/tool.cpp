#include "tool.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>

namespace dem::tool {

std::string oneLine(const std::string& message) {
    std::string s = message;
    for (char& c : s)
        if (c == '\n' || c == '\r') c = ' ';
    return s;
}

void printError(const std::string& tool, const std::string& message) {
    std::cerr << tool << ": error: " << oneLine(message) << "\n";
}

int run(Tool& tool, int argc, char** argv, const std::function<int(po::variables_map&)>& body) {
    po::options_description common("Common options");
    common.add_options()("help,h", "print this help")("version", "print the version");
    po::options_description all;
    all.add(tool.options).add(common);
    try {
        po::variables_map vm;
        po::store(
            po::command_line_parser(argc, argv).options(all).positional(tool.positional).run(), vm);
        if (vm.count("help")) {
            std::cout << tool.synopsis << "\n\n" << tool.summary << "\n\n" << all << "\n";
            return 0;
        }
        if (vm.count("version")) {
            std::cout << tool.name << " (dem2d) " << DEM_VERSION << " (" << DEM_BUILD_TYPE << ")\n";
            return 0;
        }
        po::notify(vm);
        return body(vm);
    } catch (const UsageError& e) {
        printError(tool.name, e.what());
        return 2;
    } catch (const po::error& e) {
        printError(tool.name, e.what());
        return 2;
    } catch (const std::exception& e) {
        printError(tool.name, e.what());
        return 1;
    }
}

std::pair<double, double> parseStrainWindow(const std::string& text) {
    const auto colon = text.find(':');
    std::size_t used_a = 0, used_b = 0;
    double a = 0.0, b = 0.0;
    try {
        if (colon != std::string::npos) {
            a = std::stod(text.substr(0, colon), &used_a);
            b = std::stod(text.substr(colon + 1), &used_b);
        }
    } catch (const std::exception&) {
        used_a = 0;
    }
    if (colon == std::string::npos || used_a != colon || used_b != text.size() - colon - 1 ||
        !(b >= a))
        throw UsageError("window = " + text + ": must be START:END in strain, START <= END");
    return {a, b};
}

nlohmann::ordered_json jsonNumber(double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

std::ofstream createOutput(const std::string& path) {
    if (std::filesystem::exists(path))
        throw std::runtime_error(path + ": exists; refusing to overwrite");
    std::ofstream out(path);
    if (!out) throw std::runtime_error(path + ": cannot write");
    return out;
}

} // namespace dem::tool
