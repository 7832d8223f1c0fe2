#include "libdem/params/run_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dem {
namespace {

[[noreturn]] void bad(const std::string& key, double value, const std::string& rule) {
    std::ostringstream m;
    m << key << " = " << value << ": " << rule;
    throw std::invalid_argument(m.str());
}

} // namespace

std::int64_t RunParameters::targetSteps() const {
    if (steps >= 0) return steps;
    return static_cast<std::int64_t>(std::ceil(strain / (std::fabs(shear_rate) * dt) - 1e-9));
}

void RunParameters::validate() const {
    if (from_lammps.empty()) {
        if (n < 2) bad("N", n, "need at least 2 particles");
        if (!(phi > 0.0 && phi < 1.0)) bad("phi", phi, "must lie in (0, 1)");
        if (!(diameter_ratio >= 1.0)) bad("diameter-ratio", diameter_ratio, "must be >= 1");
    }
    if (contact.attraction < 0.0 || !std::isfinite(contact.attraction)) bad("attraction", contact.attraction, "must be >= 0");
    if (!(dt > 0.0) || !std::isfinite(dt)) bad("dt", dt, "must be > 0");
    if (!std::isfinite(shear_rate)) bad("shear-rate", shear_rate, "must be finite");
    if (steps < -1) bad("steps", static_cast<double>(steps), "must be >= 0");
    if (steps < 0) {
        if (!(strain >= 0.0) || !std::isfinite(strain)) bad("strain", strain, "must be >= 0");
        if (shear_rate == 0.0) bad("shear-rate", 0.0, "is zero, so the strain target cannot be reached: give --steps");
    }
    if (!(skin > 0.0)) bad("skin", skin, "must be > 0");
    if (sample_interval < 1) bad("sample-interval", static_cast<double>(sample_interval), "must be >= 1");
    if (frame_interval < 0) bad("frame-interval", static_cast<double>(frame_interval), "must be >= 0");
    if (!(window_end >= window_start)) bad("window-end", window_end, "must be >= window-start");
    if (profile_bins < 0) bad("profile-bins", profile_bins, "must be >= 0");
    if (threads < 1) bad("threads", threads, "must be >= 1");
    if (!(relax_ke > 0.0)) bad("relax-ke", relax_ke, "must be > 0");
    if (relax_drag < 0.0) bad("relax-drag", relax_drag, "must be >= 0");
    if (relax_max_steps < 1) bad("relax-max-steps", static_cast<double>(relax_max_steps), "must be >= 1");
    if (out.empty()) throw std::invalid_argument("out: an output file name is required");
}

std::vector<NamedParameter> physicsParameters(const RunParameters& p) {
    using I = std::int64_t;
    return {
        {"N", I{p.n}},
        {"phi", p.phi},
        {"diameter-ratio", p.diameter_ratio},
        {"seed", static_cast<I>(p.seed)},
        {"relax-ke", p.relax_ke},
        {"relax-drag", p.relax_drag},
        {"relax-max-steps", p.relax_max_steps},
        {"from-lammps", p.from_lammps},
        {"kn", p.contact.kn},
        {"kt", p.contact.kt},
        {"mu", p.contact.mu},
        {"gamma-n", p.contact.gamma_n},
        {"attraction", p.contact.attraction},
        {"shear-rate", p.shear_rate},
        {"strain", p.strain},
        {"steps", p.steps},
        {"dt", p.dt},
        {"skin", p.skin},
        {"sample-interval", p.sample_interval},
        {"frame-interval", p.frame_interval},
        {"window-start", p.window_start},
        {"window-end", p.window_end},
        {"profile-bins", I{p.profile_bins}},
    };
}

} // namespace dem
