// dem-dist: single-particle and contact-force distributions pooled over the frames of a strain
// window.
#include "common/run_file_tool.hpp"

#include "libanalysis/dist/contact_distributions.hpp"
#include "libanalysis/dist/particle_distributions.hpp"
#include "libanalysis/stats/block_average.hpp"
#include "libdem/format/json_text.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

namespace {

using dem::analysis::Histogram;

/// Bin centres and densities of a PDF.
dem::Json pdf(const Histogram& h) {
    dem::Json x = dem::Json::array(), d = dem::Json::array();
    const auto density = h.density();
    for (std::size_t b = 0; b < density.size(); ++b) {
        x.push_back(h.lo + (static_cast<double>(b) + 0.5) * h.width());
        d.push_back(density[b]);
    }
    return {{"x", x},           {"density", d},     {"values", h.total},
            {"below", h.below}, {"above", h.above}, {"bin_width", h.width()}};
}

/// Upper bin edges and the CDF, with the median.
dem::Json cdf(const Histogram& s) {
    dem::Json edges = dem::Json::array(), c = dem::Json::array();
    const auto v = s.cumulative();
    for (std::size_t b = 0; b < v.size(); ++b) {
        edges.push_back(s.lo + static_cast<double>(b + 1) * s.width());
        c.push_back(v[b]);
    }
    return {{"x", edges},
            {"cdf", c},
            {"values", s.total},
            {"above", s.above},
            {"median", dem::tool::jsonNumber(s.quantile(0.5))}};
}

double mean(const std::vector<double>& v) {
    return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                     : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

/// CSV rows file,quantity,x,value of a PDF (bin centres) or a CDF (upper edges).
void rows(const std::string& path, const std::string& q, const Histogram& h, bool is_cdf) {
    const auto v = is_cdf ? h.cumulative() : h.density();
    for (std::size_t b = 0; b < v.size(); ++b)
        std::cout << path << ',' << q << ','
                  << h.lo + (static_cast<double>(b) + (is_cdf ? 1.0 : 0.5)) * h.width() << ','
                  << v[b] << '\n';
}

const char* const kPairTypeNames[] = {"1-1", "1-2", "2-2"};

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{"dem-dist",
                      "dem-dist RUN.h5 [RUN.h5 ...] [--window A:B] [--csv] [--by-species] "
                      "[--require-pairs]",
                      "Distributions pooled over the frames of a strain window: the PDFs of "
                      "p_i/p_rms and tau_i/tau_rms (each frame by its own rms), the CDF of "
                      "|omega_i|/(rate/2) with its median, and from the frames' pairs (schema "
                      "1.5) the PDFs of the contact normal and tangential forces over <F_n>, the "
                      "mobilisation |F_t|/(mu |F_n|) and the fraction of contacts at the Coulomb "
                      "limit."};
    dem::tool::RunFileArguments args;
    dem::tool::addRunFileOptions(t, args, "rows file,quantity,x,value instead of JSON");
    bool by_species = false, require_pairs = false;
    t.options.add_options()("by-species", po::bool_switch(&by_species),
                            "also each distribution of species 1 (small) and 2 (large) alone, "
                            "and the normal-force PDF of each pair type (1-1, 1-2, 2-2)")(
        "require-pairs", po::bool_switch(&require_pairs),
        "refuse a file whose frames have no pairs (before schema 1.5) instead of leaving the "
        "contact distributions out");
    const std::vector<std::string>& files = args.files;
    const bool& csv = args.csv;
    return dem::tool::run(t, argc, argv, [&](po::variables_map&) {
        dem::tool::checkRunFileArguments(args);
        dem::tool::Output output(args.out);
        dem::Json records = dem::Json::array();
        if (csv) std::cout << "file,quantity,x,value\n";
        std::cout.precision(std::numeric_limits<double>::max_digits10);
        for (const std::string& path : files) {
            const dem::tool::OpenedRun run = dem::tool::openRun(path, args.window);
            if (require_pairs) dem::tool::requirePairs(run, path, "--require-pairs");
            const double from = run.from, to = run.to;
            const dem::RunFileReader& file = run.file;
            const auto w = dem::analysis::frameWindow(file, from, to);
            dem::analysis::requireFrames(w, path);
            dem::analysis::ParticleDistributions d;
            dem::analysis::ContactDistributions c(run.parameters.contact.mu);
            const bool pairs = file.hasPairs();
            std::vector<dem::analysis::FramePass*> passes{&d};
            if (pairs) passes.push_back(&c);
            dem::analysis::PassGroup group(passes);
            try {
                dem::analysis::runPass(file, w, group);
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error(path + ": " + e.what());
            }
            const dem::analysis::BlockEstimate coulomb =
                dem::analysis::blockAverage(c.coulombFractions());
            if (csv) {
                rows(path, "pressure_pdf", d.pressure(), false);
                rows(path, "torque_pdf", d.torque(), false);
                rows(path, "spin_cdf", d.spin(), true);
                std::cout << path << ",spin_median,," << d.spin().quantile(0.5) << '\n';
                if (pairs) {
                    rows(path, "normal_force_pdf", c.normal(), false);
                    rows(path, "tangential_force_pdf", c.tangential(), false);
                    if (c.mu() > 0.0) {
                        rows(path, "mobilisation_pdf", c.mobilisation(), false);
                        std::cout << path << ",coulomb_fraction,," << coulomb.mean << '\n'
                                  << path << ",coulomb_fraction_error,," << coulomb.error << '\n';
                    }
                }
                if (by_species) {
                    for (int s : {1, 2}) {
                        const std::string tag = "_species" + std::to_string(s);
                        rows(path, "pressure_pdf" + tag, d.pressureOfSpecies(s), false);
                        rows(path, "torque_pdf" + tag, d.torqueOfSpecies(s), false);
                        rows(path, "spin_cdf" + tag, d.spinOfSpecies(s), true);
                    }
                    if (pairs)
                        for (std::size_t k = 0; k < 3; ++k)
                            rows(path, std::string("normal_force_pdf_") + kPairTypeNames[k],
                                 c.normalByPairType(k), false);
                }
                continue;
            }
            dem::Json record = {{"file", path},
                                {"window", {from, to}},
                                {"frames", d.frames()},
                                {"particles", d.particles()},
                                {"pressure_pdf", pdf(d.pressure())},
                                {"torque_pdf", pdf(d.torque())},
                                {"spin_cdf", cdf(d.spin())}};
            if (pairs) {
                dem::Json contacts = {{"mean_contacts", mean(c.contacts())},
                                      {"mean_shell_pairs", mean(c.shellPairs())},
                                      {"mu", c.mu()},
                                      {"normal_force_pdf", pdf(c.normal())},
                                      {"tangential_force_pdf", pdf(c.tangential())},
                                      {"mobilisation_pdf", nullptr},
                                      {"coulomb_fraction", nullptr}};
                if (c.mu() > 0.0) {
                    contacts["mobilisation_pdf"] = pdf(c.mobilisation());
                    contacts["coulomb_fraction"] = {{"mean", dem::tool::jsonNumber(coulomb.mean)},
                                                    {"error", dem::tool::jsonNumber(coulomb.error)},
                                                    {"frames", coulomb.samples},
                                                    {"blocks", coulomb.blocks},
                                                    {"plateau", coulomb.plateau}};
                }
                record["contacts"] = contacts;
            } else {
                record["contacts"] = nullptr;
                const dem::SchemaVersion v = file.version();
                record["note"] = "no contact distributions: the frames of this file (schema " +
                                 std::to_string(v.major) + "." + std::to_string(v.minor) +
                                 ") have no pairs";
            }
            if (by_species) {
                dem::Json species = dem::Json::object();
                for (int s : {1, 2})
                    species[std::to_string(s)] = {{"pressure_pdf", pdf(d.pressureOfSpecies(s))},
                                                  {"torque_pdf", pdf(d.torqueOfSpecies(s))},
                                                  {"spin_cdf", cdf(d.spinOfSpecies(s))}};
                record["species"] = species;
                if (pairs) {
                    dem::Json types = dem::Json::object();
                    for (std::size_t k = 0; k < 3; ++k)
                        types[kPairTypeNames[k]] = pdf(c.normalByPairType(k));
                    record["contacts"]["normal_force_pdf_by_pair_type"] = types;
                }
            }
            records.push_back(record);
        }
        if (!csv)
            std::cout << records.dump(1, ' ', false, dem::Json::error_handler_t::replace) << "\n";
        output.commit();
        return 0;
    });
}
