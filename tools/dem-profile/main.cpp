// dem-profile: coarse-grained fields across the gradient direction y, averaged over the frames of a
// strain window (libanalysis/profile/shear_profile.hpp).
#include "common/run_file_tool.hpp"

#include "libanalysis/profile/shear_profile.hpp"
#include "libdem/format/json_text.hpp"
#include "libdem/format/run_file_reader.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

namespace {

using Field = std::vector<double>;

/// The fields of the output, in the order of the CSV columns.
const std::vector<std::string>& fieldNames() {
    static const std::vector<std::string> names = {"rho",
                                                   "V_x",
                                                   "shear_rate",
                                                   "phi",
                                                   "omega",
                                                   "tau_rms",
                                                   "p",
                                                   "sigma_xy",
                                                   "sigma_xy_contact",
                                                   "sigma_xy_kinetic",
                                                   "sigma_yx",
                                                   "sigma_xx",
                                                   "sigma_yy"};
    return names;
}

double mean(const Field& v) {
    return v.empty() ? std::numeric_limits<double>::quiet_NaN()
                     : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

struct Profile {
    std::vector<std::pair<std::string, Field>> fields; ///< empty Field: not known (no pairs)
    const Field& operator[](const std::string& name) const {
        for (const auto& [n, f] : fields)
            if (n == name) return f;
        throw std::logic_error("no field " + name);
    }
};

Profile fieldsOf(const dem::analysis::ShearProfile& s) {
    const std::size_t n = s.grid().cells;
    const bool contact = s.hasContactStress();
    using Part = double dem::StressTensor::*;
    auto component = [&](Part part, bool with_contact, bool with_kinetic) {
        Field f(n);
        for (std::size_t k = 0; k < n; ++k)
            f[k] = (with_contact ? s.contactStress()[k].*part : 0.0) +
                   (with_kinetic ? s.kineticStress()[k].*part : 0.0);
        return f;
    };
    Field p;
    if (contact) {
        p.resize(n);
        for (std::size_t k = 0; k < n; ++k)
            p[k] = s.contactStress()[k].pressure() + s.kineticStress()[k].pressure();
    }
    auto ifContact = [&](Field f) { return contact ? std::move(f) : Field{}; };
    Profile out;
    out.fields = {{"rho", s.massDensity()},
                  {"V_x", s.velocity()},
                  {"shear_rate", s.shearRate()},
                  {"phi", s.packingFraction()},
                  {"omega", s.spin()},
                  {"tau_rms", s.torqueRms()},
                  {"p", p},
                  {"sigma_xy", ifContact(component(&dem::StressTensor::xy, true, true))},
                  {"sigma_xy_contact", ifContact(component(&dem::StressTensor::xy, true, false))},
                  {"sigma_xy_kinetic", component(&dem::StressTensor::xy, false, true)},
                  {"sigma_yx", ifContact(component(&dem::StressTensor::yx, true, true))},
                  {"sigma_xx", ifContact(component(&dem::StressTensor::xx, true, true))},
                  {"sigma_yy", ifContact(component(&dem::StressTensor::yy, true, true))}};
    return out;
}

dem::Json array(const Field& f) {
    if (f.empty()) return nullptr;
    dem::Json a = dem::Json::array();
    for (double x : f)
        a.push_back(dem::tool::jsonNumber(x));
    return a;
}

dem::Json meanOf(const Field& f) {
    return f.empty() ? dem::Json(nullptr) : dem::tool::jsonNumber(mean(f));
}

} // namespace

int main(int argc, char** argv) {
    dem::tool::Tool t{"dem-profile",
                      "dem-profile RUN.h5 [RUN.h5 ...] [--window A:B] [--width W] [--points N] "
                      "[--require-pairs] [--csv]",
                      "Coarse-grained fields across the gradient direction y (Gaussian kernel of "
                      "width W cut at 3W), averaged over the frames of a strain window: V_x, "
                      "dV_x/dy, phi, omega, tau_rms, p and the stress with its contact and kinetic "
                      "parts; the uniformity of sigma_xy and the widths of the bands that carry "
                      "50 % and 90 % of the velocity jump."};
    dem::tool::RunFileArguments args;
    dem::tool::addRunFileOptions(t, args, "rows file,y,<field>... (one per y) instead of JSON");
    double width = 1.0;
    int points = 0;
    bool require_pairs = false;
    t.options.add_options()("width", po::value(&width)->default_value(1.0),
                            "kernel width W: the Gaussian's standard deviation [d0]")(
        "points", po::value(&points),
        "number of points (cells) across ly (default: the fewest with spacing <= W/2)")(
        "require-pairs", po::bool_switch(&require_pairs),
        "fail on a file whose frames hold no pairs (before schema 1.5) instead of giving the "
        "stress fields as null");
    const std::vector<std::string>& files = args.files;
    const bool& csv = args.csv;
    return dem::tool::run(t, argc, argv, [&](po::variables_map& vm) {
        dem::tool::checkRunFileArguments(args);
        dem::tool::Output output(args.out);
        if (!(width > 0.0) || !std::isfinite(width)) {
            char m[128];
            std::snprintf(m, sizeof m, "--width = %g: must be a positive number of d0", width);
            throw dem::tool::UsageError(m);
        }
        if (vm.count("points") && points < 1)
            throw dem::tool::UsageError("--points = " + std::to_string(points) +
                                        ": must be at least 1");
        dem::Json records = dem::Json::array();
        std::cout.precision(std::numeric_limits<double>::max_digits10);
        if (csv) {
            std::cout << "file,y";
            for (const auto& name : fieldNames())
                std::cout << ',' << name;
            std::cout << '\n';
        }
        for (const std::string& path : files) {
            const dem::tool::OpenedRun run = dem::tool::openRun(path, args.window);
            // A file holds pairs in all its frames or in none: refuse before reading any.
            if (require_pairs) dem::tool::requirePairs(run, path, "--require-pairs");
            const double from = run.from, to = run.to;
            const dem::RunFileReader& file = run.file;
            const auto w = dem::analysis::frameWindow(file, from, to);
            dem::analysis::requireFrames(w, path);
            dem::analysis::ShearProfile s(width, static_cast<std::size_t>(points));
            try {
                dem::analysis::runPass(file, w, s);
            } catch (const std::invalid_argument& e) {
                throw std::runtime_error(path + ": " + e.what());
            }
            dem::Json note = nullptr;
            if (!s.hasContactStress()) {
                const std::string what =
                    std::to_string(s.frames() - s.framesWithPairs()) + " of " +
                    std::to_string(s.frames()) +
                    " frames of the window hold no pairs (written before schema 1.5)";
                note = what + ": the contact stress and the fields that need it (p, sigma_xy, "
                              "sigma_xy_contact, sigma_yx, sigma_xx, sigma_yy) are null";
            }
            const Profile prof = fieldsOf(s);
            const auto& grid = s.grid();
            if (csv) {
                for (std::size_t k = 0; k < grid.cells; ++k) {
                    std::cout << path << ',' << grid.centre(k);
                    for (const auto& name : fieldNames()) {
                        const Field& f = prof[name];
                        std::cout << ',';
                        if (!f.empty() && std::isfinite(f[k])) std::cout << f[k];
                    }
                    std::cout << '\n';
                }
                continue;
            }
            const double ly = grid.ly, u = s.shearVelocity();
            const double w50 = dem::analysis::bandWidth(s.velocity(), grid.spacing(), u, 0.5);
            const double w90 = dem::analysis::bandWidth(s.velocity(), grid.spacing(), u, 0.9);
            auto spread = [&](const char* name) {
                const Field& f = prof[name];
                return f.empty() ? dem::Json(nullptr)
                                 : dem::tool::jsonNumber(dem::analysis::relativeSpread(f));
            };
            dem::Json y = dem::Json::array();
            for (std::size_t k = 0; k < grid.cells; ++k)
                y.push_back(grid.centre(k));
            dem::Json rec = {{"file", path},
                             {"window", {from, to}},
                             {"frames", s.frames()},
                             {"particles", s.particles()},
                             {"kernel", "gaussian"},
                             {"width", width},
                             {"cutoff", s.kernel().cutoff()},
                             {"points", grid.cells},
                             {"spacing", grid.spacing()},
                             {"ly", ly},
                             {"shear_velocity", u},
                             {"note", note},
                             {"y", y}};
            for (const auto& [name, f] : prof.fields)
                rec[name] = array(f);
            rec["mean"] = {{"phi", meanOf(prof["phi"])},
                           {"shear_rate", meanOf(prof["shear_rate"])},
                           {"p", meanOf(prof["p"])},
                           {"sigma_xy", meanOf(prof["sigma_xy"])},
                           {"sigma_xy_contact", meanOf(prof["sigma_xy_contact"])},
                           {"sigma_xy_kinetic", meanOf(prof["sigma_xy_kinetic"])},
                           {"sigma_yx", meanOf(prof["sigma_yx"])}};
            rec["checks"] = {{"sigma_xy_uniformity", spread("sigma_xy")},
                             {"sigma_yx_uniformity", spread("sigma_yx")},
                             {"localization",
                              {{"w50", dem::tool::jsonNumber(w50)},
                               {"w50_over_ly", dem::tool::jsonNumber(w50 / ly)},
                               {"w90", dem::tool::jsonNumber(w90)},
                               {"w90_over_ly", dem::tool::jsonNumber(w90 / ly)}}}};
            records.push_back(std::move(rec));
        }
        if (!csv)
            std::cout << records.dump(1, ' ', false, dem::Json::error_handler_t::replace) << "\n";
        output.commit();
        return 0;
    });
}
