// dem-corr: the spatial autocorrelation of a per-particle field over the frames of a strain window
// (FFT on a grid in the sheared frame), and the torque-sign correlation by distance along the
// contact network. Definitions: libanalysis/corr/spatial_correlation.hpp, README "Spatial
// correlations: dem-corr".
#include "common/run_file_tool.hpp"

#include "libanalysis/corr/spatial_correlation.hpp"
#include "libdem/format/json_text.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {

using dem::analysis::SpatialCorrelation;

std::string fieldList() {
    std::string s;
    for (const std::string& name : dem::analysis::correlationFieldNames())
        s += (s.empty() ? "" : ", ") + name;
    return s;
}

dem::Json numbers(const std::vector<double>& v, std::size_t from = 0) {
    dem::Json a = dem::Json::array();
    for (std::size_t k = from; k < v.size(); ++k)
        a.push_back(dem::tool::jsonNumber(v[k]));
    return a;
}

/// The map's column dx and row dy values (the first entry is -floor(M/2) cells).
std::vector<double> axis(std::size_t m, double h) {
    std::vector<double> x(m);
    for (std::size_t k = 0; k < m; ++k)
        x[k] = (static_cast<double>(k) - static_cast<double>(m / 2)) * h;
    return x;
}

dem::Json networkRecord(const SpatialCorrelation& c) {
    const dem::analysis::ShellSums& s = c.shellSums();
    if (c.shellFrames() == 0) return nullptr;
    std::vector<double> value(s.shells() + 1), pairs(s.shells() + 1);
    dem::Json shell = dem::Json::array();
    for (std::size_t k = 1; k <= s.shells(); ++k) {
        shell.push_back(k);
        value[k] = s.correlation(k);
        pairs[k] = static_cast<double>(s.pairs[k]);
    }
    return {{"edges",
             c.options().attractive_shell ? "interacting pairs (r < l_c)" : "contacts (r < d_ij)"},
            {"frames", c.shellFrames()},
            {"shell", shell},
            {"C", numbers(value, 1)},
            {"pairs", numbers(pairs, 1)},
            {"frame_mean", numbers(c.shellFrameMean(), 1)}};
}

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{
        "dem-corr",
        "dem-corr RUN.h5 [RUN.h5 ...] --field spin|torque|pressure|nonaffine-velocity "
        "[--window A:B] [--cell H] [--dr W] [--map] [--keep-mean] [--network] [--shells K] "
        "[--attractive-shell] [--csv]",
        "The spatial autocorrelation C(r) of a per-particle field pooled over the frames of a "
        "strain window (FFT on a grid in the sheared frame of the Lees-Edwards cell), its "
        "correlation length, optionally the map C(dx, dy), and the torque-sign correlation by "
        "distance along the contact network (shell 1 = C_tau)."};
    dem::tool::RunFileArguments args;
    dem::tool::addRunFileOptions(t, args, "rows file,field,quantity,x,y,value instead of JSON");
    std::string field_name;
    dem::analysis::CorrelationOptions o;
    bool network = false;
    int shells = 5;
    t.options.add_options()("field", po::value(&field_name), ("the field: " + fieldList()).c_str())(
        "cell", po::value(&o.cell)->default_value(0.5),
        "largest grid spacing [d0] (the grid has ceil(L / cell) points a side)")(
        "dr", po::value(&o.dr)->default_value(0.0), "radial bin width [d0] (0: the cell)")(
        "map", po::bool_switch(&o.map), "also the 2D map C(dx, dy) (large)")(
        "keep-mean", po::bool_switch(&o.keep_mean),
        "correlate f_i itself, not its fluctuation about the frame's mean")(
        "network", po::bool_switch(&network),
        "require the network shells (a file before schema 1.5 has no pairs: error)")(
        "shells", po::value(&shells)->default_value(5),
        "network shells 1..K of the torque sign (0: none)")(
        "attractive-shell", po::bool_switch(&o.attractive_shell),
        "network edges: every interacting pair (r < l_c), not only contacts (r < d_ij)");
    return dem::tool::run(t, argc, argv, [&](po::variables_map&) {
        dem::tool::checkRunFileArguments(args);
        dem::tool::Output output(args.out);
        const auto field = dem::analysis::correlationFieldNamed(field_name);
        if (!field)
            throw dem::tool::UsageError((field_name.empty()
                                             ? std::string("no --field given")
                                             : "field = " + field_name + ": unknown") +
                                        "; the fields are " + fieldList());
        o.field = *field;
        if (!(o.cell > 0.0 && std::isfinite(o.cell)))
            throw dem::tool::UsageError("cell = " + std::to_string(o.cell) + ": must be positive");
        if (!(o.dr >= 0.0 && std::isfinite(o.dr)))
            throw dem::tool::UsageError("dr = " + std::to_string(o.dr) +
                                        ": must be positive (0: the cell)");
        if (shells < 0 || shells > 1000)
            throw dem::tool::UsageError("shells = " + std::to_string(shells) +
                                        ": must be 0 to 1000");
        if (network && shells == 0)
            throw dem::tool::UsageError("--network needs --shells of at least 1");
        o.shells = static_cast<std::size_t>(shells);
        o.require_pairs = network;

        dem::Json records = dem::Json::array();
        const bool csv = args.csv;
        if (csv) std::cout << "file,field,quantity,x,y,value\n";
        std::cout.precision(std::numeric_limits<double>::max_digits10);
        for (const std::string& path : args.files) {
            const dem::tool::OpenedRun run = dem::tool::openRun(path, args.window);
            if (network) dem::tool::requirePairs(run, path, "--network");
            const auto w = dem::analysis::frameWindow(run.file, run.from, run.to);
            dem::analysis::requireFrames(w, path);
            SpatialCorrelation c(o);
            try {
                dem::analysis::runPass(run.file, w, c);
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error(path + ": " + e.what());
            }
            const dem::analysis::ShearedGrid& g = c.grid();
            const std::vector<double> r = c.binCentres(), cr = c.correlation();
            const std::string& name = dem::analysis::nameOf(o.field);
            if (csv) {
                auto row = [&](const char* q, double x, double y, double v, bool has_y = true) {
                    std::cout << path << ',' << name << ',' << q << ',';
                    if (std::isfinite(x)) std::cout << x;
                    std::cout << ',';
                    if (has_y) std::cout << y;
                    std::cout << ',';
                    if (std::isfinite(v)) std::cout << v; // empty: no value (NaN)
                    std::cout << '\n';
                };
                const double none = std::numeric_limits<double>::quiet_NaN();
                for (std::size_t k = 0; k < r.size(); ++k)
                    row("C_r", r[k], 0.0, cr[k], false);
                for (std::size_t k = 0; k < r.size(); ++k)
                    row("pairs_r", r[k], 0.0, c.pairCount()[k], false);
                row("correlation_length", none, 0.0, c.correlationLength(), false);
                row("mean_square", none, 0.0, c.meanSquare(), false);
                if (o.map) {
                    const auto m = c.mapCorrelation();
                    const auto dx = axis(g.mx, g.hx), dy = axis(g.my, g.hy);
                    for (std::size_t b = 0; b < g.my; ++b)
                        for (std::size_t a = 0; a < g.mx; ++a)
                            row("map", dx[a], dy[b], m[b * g.mx + a]);
                }
                if (c.shellFrames() > 0) {
                    const auto& s = c.shellSums();
                    const auto fm = c.shellFrameMean();
                    for (std::size_t k = 1; k <= s.shells(); ++k) {
                        const double kk = static_cast<double>(k);
                        row("torque_sign_shell", kk, 0.0, s.correlation(k), false);
                        row("torque_sign_shell_pairs", kk, 0.0, static_cast<double>(s.pairs[k]),
                            false);
                        row("torque_sign_shell_frame_mean", kk, 0.0, fm[k], false);
                    }
                }
                continue;
            }
            dem::Json rec = {{"file", path},
                             {"field", name},
                             {"window", {run.from, run.to}},
                             {"frames", c.frames()},
                             {"particles", c.particles()},
                             {"mean_removed", !o.keep_mean},
                             {"grid",
                              {{"mx", g.mx},
                               {"my", g.my},
                               {"hx", g.hx},
                               {"hy", g.hy},
                               {"fftw_plan", "FFTW_ESTIMATE"}}},
                             {"cell", o.cell},
                             {"dr", c.dr()},
                             {"mean_square", dem::tool::jsonNumber(c.meanSquare())},
                             {"r", numbers(r)},
                             {"C_r", numbers(cr)},
                             {"pairs_r", numbers(c.pairCount())},
                             {"correlation_length", dem::tool::jsonNumber(c.correlationLength())}};
            if (o.map) {
                const auto m = c.mapCorrelation();
                dem::Json rows = dem::Json::array();
                for (std::size_t b = 0; b < g.my; ++b)
                    rows.push_back(numbers(
                        std::vector<double>(m.begin() + b * g.mx, m.begin() + (b + 1) * g.mx)));
                rec["map"] = {{"dx", numbers(axis(g.mx, g.hx))},
                              {"dy", numbers(axis(g.my, g.hy))},
                              {"C", rows}};
            }
            if (o.shells > 0) rec["torque_sign_by_network_distance"] = networkRecord(c);
            records.push_back(rec);
        }
        if (!csv)
            std::cout << records.dump(1, ' ', false, dem::Json::error_handler_t::replace) << "\n";
        output.commit();
        return 0;
    });
}
