// dem-dist: single-particle distributions pooled over the frames of a strain window.
#include "common/run_file_tool.hpp"

#include "libanalysis/dist/particle_distributions.hpp"
#include "libdem/format/json_text.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace {

/// Bin centres and densities of a PDF.
dem::Json pdf(const dem::analysis::Histogram& h) {
    dem::Json x = dem::Json::array(), d = dem::Json::array();
    const auto density = h.density();
    for (std::size_t b = 0; b < density.size(); ++b) {
        x.push_back(h.lo + (static_cast<double>(b) + 0.5) * h.width());
        d.push_back(density[b]);
    }
    return {{"x", x},           {"density", d},     {"values", h.total},
            {"below", h.below}, {"above", h.above}, {"bin_width", h.width()}};
}

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{"dem-dist", "dem-dist RUN.h5 [RUN.h5 ...] [--window A:B] [--csv]",
                      "Single-particle distributions pooled over the frames of a strain window: "
                      "the PDFs of p_i/p_rms and tau_i/tau_rms (each frame by its own rms), and "
                      "the CDF of |omega_i|/(rate/2) with its median."};
    dem::tool::RunFileArguments args;
    dem::tool::addRunFileOptions(t, args, "rows file,quantity,x,value instead of JSON");
    const std::vector<std::string>& files = args.files;
    const bool& csv = args.csv;
    return dem::tool::run(t, argc, argv, [&](po::variables_map&) {
        dem::tool::checkRunFileArguments(args);
        dem::Json records = dem::Json::array();
        if (csv) std::cout << "file,quantity,x,value\n";
        std::cout.precision(std::numeric_limits<double>::max_digits10);
        for (const std::string& path : files) {
            const dem::tool::OpenedRun run = dem::tool::openRun(path, args.window);
            const double from = run.from, to = run.to;
            const dem::RunFileReader& file = run.file;
            const auto w = dem::analysis::frameWindow(file, from, to);
            if (w.frames.empty()) {
                char m[256];
                std::snprintf(m, sizeof m,
                              ": no frame in the window %g <= strain <= %g (%zu frames in all; "
                              "set frame-interval so that the window holds some)",
                              from, to, file.frameCount());
                throw std::runtime_error(path + m);
            }
            dem::analysis::ParticleDistributions d;
            try {
                dem::analysis::runPass(file, w, d);
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error(path + ": " + e.what());
            }
            const double median = d.spin().quantile(0.5);
            if (csv) {
                auto rows = [&](const char* q, const dem::analysis::Histogram& h, bool cdf) {
                    const auto v = cdf ? h.cumulative() : h.density();
                    for (std::size_t b = 0; b < v.size(); ++b)
                        std::cout << path << ',' << q << ','
                                  << h.lo + (static_cast<double>(b) + (cdf ? 1.0 : 0.5)) * h.width()
                                  << ',' << v[b] << '\n';
                };
                rows("pressure_pdf", d.pressure(), false);
                rows("torque_pdf", d.torque(), false);
                rows("spin_cdf", d.spin(), true);
                std::cout << path << ",spin_median,," << median << '\n';
                continue;
            }
            const auto& s = d.spin();
            dem::Json edges = dem::Json::array(), cdf = dem::Json::array();
            const auto c = s.cumulative();
            for (std::size_t b = 0; b < c.size(); ++b) {
                edges.push_back(s.lo + static_cast<double>(b + 1) * s.width());
                cdf.push_back(c[b]);
            }
            records.push_back({{"file", path},
                               {"window", {from, to}},
                               {"frames", d.frames()},
                               {"particles", d.particles()},
                               {"pressure_pdf", pdf(d.pressure())},
                               {"torque_pdf", pdf(d.torque())},
                               {"spin_cdf",
                                {{"x", edges},
                                 {"cdf", cdf},
                                 {"values", s.total},
                                 {"above", s.above},
                                 {"median", dem::tool::jsonNumber(median)}}}});
        }
        if (!csv)
            std::cout << records.dump(1, ' ', false, dem::Json::error_handler_t::replace) << "\n";
        return 0;
    });
}
