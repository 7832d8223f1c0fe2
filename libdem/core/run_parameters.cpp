#include "libdem/core/run_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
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

std::int64_t RunParameters::targetStepFrom(std::int64_t step, double accumulated_strain) const {
    if (steps >= 0) return steps;
    const double remaining = strain - accumulated_strain;
    if (remaining <= 0.0) return step;
    return step +
           static_cast<std::int64_t>(std::ceil(remaining / (std::fabs(shear_rate) * dt) - 1e-9));
}

ChangeRule changeRule(const std::string& key) {
    static const char* const recorded[] = {"shear-rate", "attraction", "kn", "kt", "mu", "gamma-n"};
    static const char* const fixed[] = {"N", "phi", "diameter-ratio", "seed", "from-lammps", "dt"};
    for (const char* k : recorded)
        if (key == k) return ChangeRule::Recorded;
    for (const char* k : fixed)
        if (key == k) return ChangeRule::Fixed;
    return ChangeRule::Free;
}

void RunParameters::validate() const {
    if (from_lammps.empty()) {
        if (n < 2) bad("N", n, "need at least 2 particles");
        if (!(phi > 0.0 && phi < 1.0)) bad("phi", phi, "must lie in (0, 1)");
        if (!(diameter_ratio >= 1.0)) bad("diameter-ratio", diameter_ratio, "must be >= 1");
    }
    if (contact.attraction < 0.0 || !std::isfinite(contact.attraction))
        bad("attraction", contact.attraction, "must be >= 0");
    if (!(dt > 0.0) || !std::isfinite(dt)) bad("dt", dt, "must be > 0");
    if (!std::isfinite(shear_rate)) bad("shear-rate", shear_rate, "must be finite");
    if (steps < -1) bad("steps", static_cast<double>(steps), "must be >= 0");
    if (steps < 0) {
        if (!(strain >= 0.0) || !std::isfinite(strain)) bad("strain", strain, "must be >= 0");
        if (shear_rate == 0.0)
            bad("shear-rate", 0.0, "is zero, so the strain target cannot be reached: give --steps");
    }
    if (!(skin > 0.0)) bad("skin", skin, "must be > 0");
    if (!(overlap_guard >= 0.0 && overlap_guard < 1.0))
        bad("overlap-guard", overlap_guard, "must lie in [0, 1)");
    if (sample_interval < 1)
        bad("sample-interval", static_cast<double>(sample_interval), "must be >= 1");
    if (frame_interval < 0)
        bad("frame-interval", static_cast<double>(frame_interval), "must be >= 0");
    if (!(window_end >= window_start)) bad("window-end", window_end, "must be >= window-start");
    if (profile_bins < 0) bad("profile-bins", profile_bins, "must be >= 0");
    if (threads < 1) bad("threads", threads, "must be >= 1");
    if (!(relax_ke > 0.0)) bad("relax-ke", relax_ke, "must be > 0");
    if (relax_drag < 0.0) bad("relax-drag", relax_drag, "must be >= 0");
    if (relax_max_steps < 1)
        bad("relax-max-steps", static_cast<double>(relax_max_steps), "must be >= 1");
    if (checkpoint_interval < 0)
        bad("checkpoint-interval", static_cast<double>(checkpoint_interval), "must be >= 0");
    if (checkpoint_strain < 0.0) bad("checkpoint-strain", checkpoint_strain, "must be >= 0");
    if (checkpoint_wall < 0.0) bad("checkpoint-wall", checkpoint_wall, "must be >= 0");
    if (seed > static_cast<std::uint64_t>(INT64_MAX))
        bad("seed", static_cast<double>(seed), "must be < 2^63");
    if (out.empty()) throw std::invalid_argument("out: an output file name is required");
}

namespace {

/// One physics key: how to read it from and write it into RunParameters.
struct KeyBinding {
    const char* name;
    std::function<ParameterValue(const RunParameters&)> get;
    std::function<void(RunParameters&, const ParameterValue&)> set;
};

template <class T> T as(const ParameterValue& v, const char* key) {
    if constexpr (std::is_same_v<T, double>) {
        if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
    }
    if (const auto* x = std::get_if<T>(&v)) return *x;
    throw std::invalid_argument(std::string(key) + ": stored value has the wrong type");
}

/// A key stored as `Stored` (int64, double or string) whose field `access(p)` returns.
template <class Stored, class Access> KeyBinding key(const char* name, Access access) {
    return {name,
            [access](const RunParameters& p) -> ParameterValue {
                return static_cast<Stored>(access(const_cast<RunParameters&>(p)));
            },
            [access, name](RunParameters& p, const ParameterValue& v) {
                auto& field = access(p);
                field = static_cast<std::remove_reference_t<decltype(field)>>(as<Stored>(v, name));
            }};
}

using I = std::int64_t;
using S = std::string;

// The single list of physics keys, in file order.
const std::vector<KeyBinding>& bindings() {
    static const std::vector<KeyBinding> table = {
        key<I>(
            "N", [](RunParameters & p) -> auto& { return p.n; }),
        key<double>(
            "phi", [](RunParameters & p) -> auto& { return p.phi; }),
        key<double>(
            "diameter-ratio", [](RunParameters & p) -> auto& { return p.diameter_ratio; }),
        key<I>(
            "seed", [](RunParameters & p) -> auto& { return p.seed; }),
        key<double>(
            "relax-ke", [](RunParameters & p) -> auto& { return p.relax_ke; }),
        key<double>(
            "relax-drag", [](RunParameters & p) -> auto& { return p.relax_drag; }),
        key<I>(
            "relax-max-steps", [](RunParameters & p) -> auto& { return p.relax_max_steps; }),
        key<S>(
            "from-lammps", [](RunParameters & p) -> auto& { return p.from_lammps; }),
        key<double>(
            "kn", [](RunParameters & p) -> auto& { return p.contact.kn; }),
        key<double>(
            "kt", [](RunParameters & p) -> auto& { return p.contact.kt; }),
        key<double>(
            "mu", [](RunParameters & p) -> auto& { return p.contact.mu; }),
        key<double>(
            "gamma-n", [](RunParameters & p) -> auto& { return p.contact.gamma_n; }),
        key<double>(
            "attraction", [](RunParameters & p) -> auto& { return p.contact.attraction; }),
        key<double>(
            "shear-rate", [](RunParameters & p) -> auto& { return p.shear_rate; }),
        key<double>(
            "strain", [](RunParameters & p) -> auto& { return p.strain; }),
        key<I>(
            "steps", [](RunParameters & p) -> auto& { return p.steps; }),
        key<double>(
            "dt", [](RunParameters & p) -> auto& { return p.dt; }),
        key<double>(
            "skin", [](RunParameters & p) -> auto& { return p.skin; }),
        key<double>(
            "overlap-guard", [](RunParameters & p) -> auto& { return p.overlap_guard; }),
        key<I>(
            "sample-interval", [](RunParameters & p) -> auto& { return p.sample_interval; }),
        key<I>(
            "frame-interval", [](RunParameters & p) -> auto& { return p.frame_interval; }),
        key<double>(
            "window-start", [](RunParameters & p) -> auto& { return p.window_start; }),
        key<double>(
            "window-end", [](RunParameters & p) -> auto& { return p.window_end; }),
        key<I>(
            "profile-bins", [](RunParameters & p) -> auto& { return p.profile_bins; }),
        key<I>(
            "checkpoint-interval",
            [](RunParameters & p) -> auto& { return p.checkpoint_interval; }),
        key<double>(
            "checkpoint-strain", [](RunParameters & p) -> auto& { return p.checkpoint_strain; }),
        key<double>(
            "checkpoint-wall", [](RunParameters & p) -> auto& { return p.checkpoint_wall; }),
    };
    return table;
}

} // namespace

std::vector<NamedParameter> physicsParameters(const RunParameters& p) {
    std::vector<NamedParameter> out;
    for (const KeyBinding& b : bindings())
        out.push_back({b.name, b.get(p)});
    return out;
}

void setParameter(RunParameters& p, const NamedParameter& value) {
    for (const KeyBinding& b : bindings())
        if (value.name == b.name) return b.set(p, value.value);
    throw std::invalid_argument("unknown parameter '" + value.name + "'");
}

std::string formatValue(const ParameterValue& v) {
    std::ostringstream s;
    s.precision(17);
    std::visit([&](const auto& x) { s << x; }, v);
    return s.str();
}

std::string parametersToText(const RunParameters& p) {
    std::string text;
    for (const NamedParameter& n : physicsParameters(p))
        text += n.name + " = " + formatValue(n.value) + "\n";
    return text;
}

RunParameters parametersFromText(const std::string& text) {
    RunParameters p;
    const std::vector<NamedParameter> defaults = physicsParameters(p);
    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        const auto eq = line.find('=');
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        if (eq == std::string::npos)
            throw std::invalid_argument("parameter text line " + std::to_string(line_no) +
                                        ": no '='");
        auto trim = [](std::string t) {
            t.erase(0, t.find_first_not_of(" \t\r"));
            t.erase(t.find_last_not_of(" \t\r") + 1);
            return t;
        };
        const std::string key = trim(line.substr(0, eq)), value = trim(line.substr(eq + 1));
        auto it = std::find_if(defaults.begin(), defaults.end(),
                               [&](const NamedParameter& d) { return d.name == key; });
        if (it == defaults.end())
            throw std::invalid_argument("parameter text: unknown key '" + key + "'");
        NamedParameter parsed{key, value};
        try {
            if (std::holds_alternative<double>(it->value))
                parsed.value = std::stod(value);
            else if (std::holds_alternative<std::int64_t>(it->value))
                parsed.value = static_cast<std::int64_t>(std::stoll(value));
        } catch (const std::exception&) {
            throw std::invalid_argument("parameter text: '" + key + " = " + value +
                                        "' is not a number");
        }
        setParameter(p, parsed);
    }
    return p;
}

} // namespace dem
