// dem-collect: the window statistics of many runs as one CSV table, one row per run, for the
// figure scripts (scripts/figures/).
//
// The contract (README, "Many runs: dem-collect and the figure scripts"):
// * Each row is one run file, keyed by (phi, attraction, shear-rate, N), with the file as given,
//   the window, its samples, `complete`, and for every observable its mean, error and blocks:
//   the numbers dem-stats --csv prints for the same file and window, digit for digit (the same
//   windowStatistics, the same formatting).
// * Rows are sorted by the key, then the file name, so that one set of runs gives one table
//   whatever the order of the arguments (and --out finds a repeated command's table up to date).
// * A run whose samples do not reach the window's end (a run still going, or stopped early) is
//   refused, naming the file; --mark-incomplete keeps it with complete = 0 (and a run still in
//   its preparation with samples = 0 and NaN statistics).
// * Two runs with the same key are refused, naming both (a file given twice, a glob that caught
//   a copy); --allow-duplicates keeps both rows (replicas: other seeds).
// * One table is one model: runs that differ in a stored physics key other than the four of the
//   key and the seed (diameter-ratio, kn, kt, mu, gamma-n, dt) are refused, naming the key and
//   two files, since a curve through them would mix two models.
#include "common/run_file_tool.hpp"

#include "libanalysis/stats/window_statistics.hpp"
#include "libdem/core/observables.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

namespace {

/// The columns that key a row, in table order.
const std::vector<std::string>& keyNames() {
    static const std::vector<std::string> names{"phi", "attraction", "shear-rate", "N"};
    return names;
}

struct Row {
    std::string file;
    dem::RunParameters parameters;
    dem::analysis::WindowStatistics stats;
    bool complete = true;
};

/// The row key as the parameter table gives it (ParameterValue compares by value, a double key's
/// values all being doubles).
using Key = std::vector<dem::ParameterValue>;
Key keyOf(const dem::RunParameters& p) {
    Key key;
    for (const std::string& name : keyNames())
        key.push_back(dem::parameterSpec(name).get(p));
    return key;
}

/// A value as the table prints it (max_digits10, as dem-stats), or for a message with 12 digits.
std::string text(const dem::ParameterValue& v,
                 int digits = std::numeric_limits<double>::max_digits10) {
    std::ostringstream s;
    s.precision(digits);
    std::visit([&](const auto& x) { s << x; }, v);
    return s.str();
}

std::string keyText(const dem::RunParameters& p) {
    std::string out;
    for (const std::string& name : keyNames())
        out += (out.empty() ? "" : ", ") + name + " = " + text(dem::parameterSpec(name).get(p), 12);
    return out;
}

/// A file name as a CSV field: as it is (as dem-stats prints it), or quoted as RFC 4180 says when
/// it holds a comma, a quote or a line break.
std::string csvField(const std::string& s) {
    if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s)
        out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

/// The strain of half a time step: the resolution of a sample's strain, and so the tolerance by
/// which the last sample may fall short of the window's end and still reach it.
double halfStepStrain(const dem::RunParameters& p) {
    return std::max(0.5 * std::fabs(p.shear_rate) * p.dt, 1e-12);
}

/// A run still in its preparation: its parameters as stored at creation, no samples.
Row preparingRow(const std::string& path, const dem::RunFileReader& file,
                 const std::string& window) {
    Row row{path, {}, {}, false};
    const std::map<std::string, dem::ParameterValue> stored = file.parameters();
    for (const dem::ParameterSpec& spec : dem::parameterTable()) // /parameters has other attributes
        if (const auto it = stored.find(spec.name);
            spec.scope == dem::KeyScope::Stored && it != stored.end())
            spec.set(row.parameters, it->second);
    row.stats.from = row.parameters.window_start;
    row.stats.to = row.parameters.window_end;
    if (!window.empty())
        std::tie(row.stats.from, row.stats.to) = dem::tool::parseStrainWindow(window);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const std::string& name : dem::observableNames())
        if (name != dem::kStrainSeries)
            row.stats.observables.push_back({name, {nan, nan, 0, 0, 1, false}});
    return row;
}

Row readRow(const std::string& path, const std::string& window, bool mark_incomplete) {
    if (mark_incomplete && !path.ends_with(".partial")) { // openRun refuses a working copy
        const dem::RunFileReader file(path);
        if (!file.hasRun()) return preparingRow(path, file, window);
    }
    const dem::tool::OpenedRun run = dem::tool::openRun(path, window);
    Row row{path, run.parameters, dem::analysis::windowStatistics(run.file, run.from, run.to),
            true};
    const dem::analysis::WindowStatistics& w = row.stats;
    const bool reached = w.samples > 0 && w.run_last >= w.to - halfStepStrain(row.parameters);
    if (reached) return row;
    char m[400];
    if (w.samples == 0 && w.run_last >= w.to) {
        // Passed, but the window holds no sample: a window narrower than the sampling, which no
        // flag makes a row.
        std::snprintf(m, sizeof m,
                      ": no sample in the window %g <= strain <= %g (its samples span strain %g "
                      "to %g)",
                      w.from, w.to, w.run_first, w.run_last);
        throw std::runtime_error(path + m);
    }
    if (!mark_incomplete) {
        std::snprintf(m, sizeof m,
                      ": has not reached its window's end (its samples end at strain %.12g, the "
                      "window is %g to %g); --mark-incomplete keeps it with complete = 0",
                      w.run_last, w.from, w.to);
        throw std::runtime_error(path + m);
    }
    row.complete = false;
    return row;
}

/// Throws naming the key and two files when the rows differ in a stored physics key that is not
/// part of the row key (nor the seed, nor the placement's source).
void requireOneModel(const std::vector<Row>& rows) {
    static const std::set<std::string> varies{"phi", "attraction", "shear-rate",
                                              "N",   "seed",       "from-lammps"};
    for (const dem::ParameterSpec& spec : dem::parameterTable()) {
        if (spec.scope != dem::KeyScope::Stored || spec.rule == dem::ChangeRule::Free ||
            varies.count(spec.name))
            continue;
        const dem::ParameterValue first = spec.get(rows.front().parameters);
        for (const Row& r : rows)
            if (spec.get(r.parameters) != first)
                throw std::runtime_error(rows.front().file + " and " + r.file + ": differ in " +
                                         spec.name + " (" + text(first) + " and " +
                                         text(spec.get(r.parameters)) +
                                         "); one table holds one model (make one table per value)");
    }
}

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{
        "dem-collect",
        "dem-collect RUN.h5 [RUN.h5 ...] [--window A:B] [--out TABLE.csv] [--mark-incomplete] "
        "[--allow-duplicates]",
        "The window statistics of many runs (as dem-stats gives them: mean, standard error by "
        "blocking, independent blocks) as one CSV table, one row per run keyed by phi, "
        "attraction, shear-rate and N, for the figure scripts."};
    dem::tool::RunFileArguments args;
    bool mark_incomplete = false, allow_duplicates = false;
    t.options.add_options()("files", po::value(&args.files)->multitoken(),
                            "run files written by dem-sim")(
        "window", po::value(&args.window),
        "strain window START:END (default: each run's window-start:window-end)")(
        "out", po::value(&args.out),
        "write the table to this file (never replacing another: an identical file is left as it "
        "is, a different one is refused)")(
        "mark-incomplete", po::bool_switch(&mark_incomplete),
        "keep runs whose samples do not reach the window's end, with complete = 0 (default: "
        "refuse them)")("allow-duplicates", po::bool_switch(&allow_duplicates),
                        "keep several runs with the same (phi, attraction, shear-rate, N), one row "
                        "each (default: refuse them)");
    t.positional.add("files", -1);
    return dem::tool::run(t, argc, argv, [&](po::variables_map&) {
        dem::tool::checkRunFileArguments(args);
        dem::tool::Output output(args.out);
        std::vector<Row> rows;
        for (const std::string& path : args.files)
            rows.push_back(readRow(path, args.window, mark_incomplete));
        requireOneModel(rows);
        std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) {
            return std::forward_as_tuple(keyOf(a.parameters), a.file) <
                   std::forward_as_tuple(keyOf(b.parameters), b.file);
        });
        for (std::size_t k = 1; k < rows.size(); ++k)
            if (!allow_duplicates && keyOf(rows[k - 1].parameters) == keyOf(rows[k].parameters))
                throw std::runtime_error(rows[k - 1].file + " and " + rows[k].file +
                                         ": the same run key (" + keyText(rows[k].parameters) +
                                         "); --allow-duplicates keeps both rows");
        for (const Row& r : rows) {
            bool same = r.stats.observables.size() == rows.front().stats.observables.size();
            for (std::size_t i = 0; same && i < r.stats.observables.size(); ++i)
                same = r.stats.observables[i].name == rows.front().stats.observables[i].name;
            if (!same)
                throw std::runtime_error(r.file + ": its observables differ from " +
                                         rows.front().file + "'s; one table needs one set");
        }

        std::cout << "phi,attraction,shear-rate,N,file,window_start,window_end,samples,complete";
        for (const auto& o : rows.front().stats.observables)
            std::cout << ',' << o.name << ',' << o.name << "_error," << o.name << "_blocks";
        std::cout << '\n';
        std::cout.precision(std::numeric_limits<double>::max_digits10);
        for (const Row& r : rows) {
            for (const std::string& name : keyNames())
                std::cout << text(dem::parameterSpec(name).get(r.parameters)) << ',';
            std::cout << csvField(r.file) << ',' << r.stats.from << ',' << r.stats.to << ','
                      << r.stats.samples << ',' << (r.complete ? 1 : 0);
            for (const auto& o : r.stats.observables)
                std::cout << ',' << o.estimate.mean << ',' << o.estimate.error << ','
                          << o.estimate.blocks;
            std::cout << '\n';
        }
        output.commit();
        return 0;
    });
}
