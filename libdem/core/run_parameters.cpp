#include "libdem/core/run_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include <type_traits>
#include <unistd.h>

#include <boost/program_options.hpp>
#include <sstream>
#include <stdexcept>

namespace dem {
namespace {

/// Peak memory of a run per particle, measured at N = 524288 (docs/performance.md): the list,
/// its springs, the kernel's records, the particle arrays and the frame buffers.
constexpr double kBytesPerParticle = 1330.0;

double physicalMemoryBytes() {
    const long pages = sysconf(_SC_PHYS_PAGES), size = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && size > 0 ? static_cast<double>(pages) * static_cast<double>(size) : 0.0;
}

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

void RunParameters::validate() const {
    if (from_lammps.empty()) {
        if (n < 2) bad("N", n, "must be at least 2");
        const double need = kBytesPerParticle * static_cast<double>(n);
        const double have = physicalMemoryBytes();
        if (have > 0.0 && need > have) {
            std::ostringstream m;
            m << std::fixed;
            m.precision(1);
            m << "N = " << n << ": must fit in this machine's memory: a run needs about "
              << need / 1073741824.0 << " GiB (" << static_cast<int>(kBytesPerParticle)
              << " bytes a particle), and the machine has " << have / 1073741824.0 << " GiB";
            throw std::invalid_argument(m.str());
        }
        if (!(phi > 0.0 && phi < 1.0)) bad("phi", phi, "must lie in (0, 1)");
        if (!(diameter_ratio >= 1.0)) bad("diameter-ratio", diameter_ratio, "must be >= 1");
    }
    if (contact.attraction < 0.0 || !std::isfinite(contact.attraction))
        bad("attraction", contact.attraction, "must be >= 0");
    if (contact.attraction > 0.5)
        bad("attraction", contact.attraction,
            "must be at most 0.5 (the model is a short-range attraction)");
    if (!(contact.kn > 0.0) || !std::isfinite(contact.kn)) bad("kn", contact.kn, "must be > 0");
    if (!(contact.kt >= 0.0) || !std::isfinite(contact.kt)) bad("kt", contact.kt, "must be >= 0");
    if (!(contact.mu >= 0.0) || !std::isfinite(contact.mu)) bad("mu", contact.mu, "must be >= 0");
    if (!(contact.gamma_n >= 0.0) || !std::isfinite(contact.gamma_n))
        bad("gamma-n", contact.gamma_n, "must be >= 0");
    if (contact.mu > 0.0 && contact.kt == 0.0)
        bad("kt", 0.0,
            "must be > 0 with mu > 0: Coulomb friction needs a tangential spring (or set mu = 0 "
            "for frictionless disks)");
    if (!(dt > 0.0) || !std::isfinite(dt)) bad("dt", dt, "must be > 0");
    if (!std::isfinite(shear_rate)) bad("shear-rate", shear_rate, "must be finite");
    if (steps < -1) bad("steps", static_cast<double>(steps), "must be >= 0");
    if (steps < 0) {
        if (!(strain >= 0.0) || !std::isfinite(strain)) bad("strain", strain, "must be >= 0");
        if (shear_rate == 0.0)
            bad("shear-rate", 0.0,
                "must not be 0 with a strain target (it cannot be reached): give --steps");
    }
    if (!(skin > 0.0)) bad("skin", skin, "must be > 0");
    if (!(overlap_guard >= 0.0 && overlap_guard < 1.0))
        bad("overlap-guard", overlap_guard, "must lie in [0, 1)");
    if (sample_interval < 1)
        bad("sample-interval", static_cast<double>(sample_interval), "must be >= 1");
    if (frame_interval < 0)
        bad("frame-interval", static_cast<double>(frame_interval), "must be >= 0");
    if (!(frame_strain >= 0.0) || !std::isfinite(frame_strain))
        bad("frame-strain", frame_strain, "must be a finite number >= 0");
    if (!(window_end >= window_start)) bad("window-end", window_end, "must be >= window-start");
    if (profile_bins < 0) bad("profile-bins", profile_bins, "must be >= 0");
    if (threads < 0) bad("threads", threads, "must be >= 0 (0: every CPU this process may use)");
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
    if (out.empty()) throw std::invalid_argument("out = : must name an output file");
    if (shear_start != "rest" && shear_start != "affine")
        throw std::invalid_argument("shear-start = " + shear_start + ": must be rest or affine");
    if (from_lammps.find_first_of("#\n\r") != std::string::npos)
        throw std::invalid_argument("from-lammps = " + from_lammps +
                                    ": must not hold '#' or a line break (the run's parameter "
                                    "text could not store it; rename the file)");
}

namespace {

template <class T> T as(const ParameterValue& v, const char* key) {
    if constexpr (std::is_same_v<T, double>) {
        if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
    }
    if (const auto* x = std::get_if<T>(&v)) return *x;
    throw std::invalid_argument(std::string(key) + ": stored value has the wrong type");
}

using I = std::int64_t;
using S = std::string;
constexpr ChangeRule kFree = ChangeRule::Free, kRecorded = ChangeRule::Recorded,
                     kFixed = ChangeRule::Fixed;
constexpr KeyScope kStored = KeyScope::Stored, kInvocation = KeyScope::Invocation;

/// A row for a key stored as `Stored` (int64, double or string) in the field `access(p)` returns.
template <class Stored, class Access>
ParameterSpec key(const char* name, const char* default_text, const char* unit, const char* meaning,
                  ChangeRule rule, KeyScope scope, Access access) {
    return {name,
            default_text,
            unit,
            meaning,
            rule,
            scope,
            [access](const RunParameters& p) -> ParameterValue {
                return static_cast<Stored>(access(const_cast<RunParameters&>(p)));
            },
            [access, name](RunParameters& p, const ParameterValue& v) {
                auto& field = access(p);
                using Field = std::remove_reference_t<decltype(field)>;
                const Stored stored = as<Stored>(v, name);
                if constexpr (std::is_integral_v<Field>) {
                    // A value the field cannot hold is refused, never wrapped.
                    if (!std::in_range<Field>(stored))
                        throw std::invalid_argument(
                            std::string(name) + " = " + std::to_string(stored) + ": must lie in [" +
                            std::to_string(std::numeric_limits<Field>::min()) + ", " +
                            std::to_string(std::numeric_limits<Field>::max()) + "]");
                }
                field = static_cast<Field>(stored);
            },
            ParameterValue(Stored{}).index()};
}

} // namespace

const std::vector<ParameterSpec>& parameterTable() {
    // The stored keys' order is the order of /parameters and of the checkpoints' text: append new
    // keys at the end of their scope (a file's text is read by key, but its bytes follow this).
    static const std::vector<ParameterSpec> table = {
        key<I>(
            "N", "8192", "-",
            "disks, a 50:50 mixture of diameters d0 and diameter-ratio d0, mass proportional "
            "to area",
            kFixed, kStored, [](RunParameters & p) -> auto& { return p.n; }),
        key<double>(
            "phi", "0.80", "-", "packing fraction of the prepared square box", kFixed, kStored,
            [](RunParameters & p) -> auto& { return p.phi; }),
        key<double>(
            "diameter-ratio", "1.4", "-", "large/small diameter", kFixed, kStored,
            [](RunParameters & p) -> auto& { return p.diameter_ratio; }),
        key<I>(
            "seed", "1", "-", "random placement seed", kFixed, kStored,
            [](RunParameters & p) -> auto& { return p.seed; }),
        key<double>(
            "relax-ke", "1e-8", "kn d0^2",
            "the preparation ends when the kinetic energy per particle sum m v^2 / 2N "
            "falls below this",
            kFree, kStored, [](RunParameters & p) -> auto& { return p.relax_ke; }),
        key<double>(
            "relax-drag", "0.5", "m0 sqrt(kn/m0)",
            "viscous drag -relax-drag v during the preparation (LAMMPS fix viscous)", kFree,
            kStored, [](RunParameters & p) -> auto& { return p.relax_drag; }),
        key<I>(
            "relax-max-steps", "2000000", "steps", "the preparation gives up after this many steps",
            kFree, kStored, [](RunParameters & p) -> auto& { return p.relax_max_steps; }),
        key<S>(
            "from-lammps", "", "path",
            "start from this LAMMPS data file (atom_style sphere) instead of preparing", kFixed,
            kStored, [](RunParameters & p) -> auto& { return p.from_lammps; }),
        key<double>(
            "kn", "1", "kn", "normal spring constant", kRecorded, kStored,
            [](RunParameters & p) -> auto& { return p.contact.kn; }),
        key<double>(
            "kt", "1", "kn", "tangential spring constant", kRecorded, kStored,
            [](RunParameters & p) -> auto& { return p.contact.kt; }),
        key<double>(
            "mu", "1", "-", "interparticle friction coefficient mu_p", kRecorded, kStored,
            [](RunParameters & p) -> auto& { return p.contact.mu; }),
        key<double>(
            "gamma-n", "1", "sqrt(kn/m0)", "normal damping rate, eta_n = m_red gamma_n", kRecorded,
            kStored, [](RunParameters & p) -> auto& { return p.contact.gamma_n; }),
        key<double>(
            "attraction", "0", "-",
            "a: attraction range and depth, f_c = a kn d0 (paper: 1e-5, 1e-4, 1e-3)", kRecorded,
            kStored, [](RunParameters & p) -> auto& { return p.contact.attraction; }),
        key<double>(
            "shear-rate", "1e-4", "sqrt(kn/m0)",
            "imposed shear rate (flow along x, gradient along y)", kRecorded, kStored,
            [](RunParameters & p) -> auto& { return p.shear_rate; }),
        key<S>(
            "shear-start", "rest", "-",
            "velocities at step 0: rest (the prepared packing at rest; a LAMMPS data file's "
            "velocities and spins as given) or affine (v_x = rate (y - y_c) about the centre of "
            "mass, omega = -rate/2)",
            kFixed, kStored, [](RunParameters & p) -> auto& { return p.shear_start; }),
        key<double>(
            "strain", "10", "-", "target accumulated strain of the shear run", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.strain; }),
        key<I>(
            "steps", "-1", "steps",
            "target shear steps, a total for the run; -1 derives them from strain", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.steps; }),
        key<double>(
            "dt", "2.5e-3", "sqrt(m0/kn)", "time step", kFixed, kStored,
            [](RunParameters & p) -> auto& { return p.dt; }),
        key<double>(
            "skin", "0.3", "d0",
            "Verlet skin, measured in the frame that shears with the box; changes the "
            "cost, the result only to round-off. From 32768 disks on, the largest skin: "
            "each list's skin follows how long the last list lived",
            kFree, kStored, [](RunParameters & p) -> auto& { return p.skin; }),
        key<double>(
            "overlap-guard", "0.6", "-",
            "stop when a sampled overlap exceeds this fraction of d_ij; 0: off", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.overlap_guard; }),
        key<I>(
            "sample-interval", "1000", "steps", "steps between observable samples", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.sample_interval; }),
        key<I>(
            "frame-interval", "0", "steps",
            "steps between snapshot frames; 0: the first and last only", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.frame_interval; }),
        key<double>(
            "frame-strain", "0.05", "-",
            "strain between snapshot frames inside the window [window-start, window-end], "
            "which the distributions, profiles and correlations pool; 0: off",
            kFree, kStored, [](RunParameters & p) -> auto& { return p.frame_strain; }),
        key<double>(
            "window-start", "8", "-", "start of the strain window of the averages", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.window_start; }),
        key<double>(
            "window-end", "10", "-", "end of the strain window of the averages", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.window_end; }),
        key<I>(
            "profile-bins", "0", "-",
            "bins of the mean-flow profile V_x(y) for the kinetic stress; 0: about 2 d0 wide",
            kFree, kStored, [](RunParameters & p) -> auto& { return p.profile_bins; }),
        key<I>(
            "checkpoint-interval", "0", "steps", "steps between checkpoints; 0: off", kFree,
            kStored, [](RunParameters & p) -> auto& { return p.checkpoint_interval; }),
        key<double>(
            "checkpoint-strain", "0", "-", "strain between checkpoints; 0: off", kFree, kStored,
            [](RunParameters & p) -> auto& { return p.checkpoint_strain; }),
        key<double>(
            "checkpoint-wall", "600", "s", "wall-clock seconds between checkpoints; 0: off", kFree,
            kStored, [](RunParameters & p) -> auto& { return p.checkpoint_wall; }),
        key<I>(
            "threads", "0", "-",
            "OpenMP threads; 0: OMP_NUM_THREADS if set, else every CPU this process may use (its "
            "affinity mask). More than those CPUs are cut to them (see --oversubscribe); the "
            "results do not depend on the count",
            kFree, kInvocation, [](RunParameters & p) -> auto& { return p.threads; }),
        key<S>(
            "out", "run.h5", "path",
            "output run file; an existing one is never replaced unless --overwrite is given", kFree,
            kInvocation, [](RunParameters & p) -> auto& { return p.out; }),
    };
    return table;
}

RunParameters::RunParameters() {
    for (const ParameterSpec& spec : parameterTable())
        spec.set(*this, parseValue(spec, spec.default_text));
}

const ParameterSpec& parameterSpec(const std::string& name) {
    for (const ParameterSpec& spec : parameterTable())
        if (name == spec.name) return spec;
    throw std::invalid_argument("unknown parameter '" + name + "'");
}

ChangeRule changeRule(const std::string& key) {
    return parameterSpec(key).rule;
}

ParameterValue parseValue(const ParameterSpec& spec, const std::string& text) {
    std::size_t used = 0;
    try {
        switch (spec.type) {
        case 0: {
            const long long v = std::stoll(text, &used);
            if (used == text.size()) return static_cast<std::int64_t>(v);
            break;
        }
        case 1: {
            const double v = std::stod(text, &used);
            if (used == text.size()) return v;
            break;
        }
        default:
            return text;
        }
    } catch (const std::exception&) {
    }
    throw std::invalid_argument(std::string(spec.name) + " = " + text + ": must be " +
                                (spec.type == 0 ? "an integer" : "a number"));
}

std::vector<NamedParameter> physicsParameters(const RunParameters& p) {
    std::vector<NamedParameter> out;
    for (const ParameterSpec& spec : parameterTable())
        if (spec.scope == KeyScope::Stored) out.push_back({spec.name, spec.get(p)});
    return out;
}

void setParameter(RunParameters& p, const NamedParameter& value) {
    parameterSpec(value.name).set(p, value.value);
}

bool samePhysics(const RunParameters& a, const RunParameters& b) {
    for (const ParameterSpec& spec : parameterTable())
        if (spec.scope == KeyScope::Stored && spec.rule != ChangeRule::Free &&
            spec.get(a) != spec.get(b))
            return false;
    return true;
}

std::string formatValue(const ParameterValue& v) {
    std::ostringstream s;
    s.precision(17);
    std::visit([&](const auto& x) { s << x; }, v);
    return s.str();
}

namespace po = boost::program_options;

po::options_description parameterOptions(const std::string& caption, KeyScope scope) {
    po::options_description o(caption);
    for (const ParameterSpec& spec : parameterTable()) {
        if (spec.scope != scope) continue;
        const std::string help = std::string(spec.meaning) + " [" + spec.unit + "]";
        o.add_options()(spec.name,
                        po::value<std::string>()
                            ->default_value(spec.default_text)
                            ->value_name(spec.type == 2 ? "TEXT" : "NUMBER"),
                        help.c_str());
    }
    return o;
}

std::vector<std::string> applyOptions(RunParameters& p, const po::variables_map& vm) {
    std::vector<std::string> set;
    for (const ParameterSpec& spec : parameterTable()) {
        auto it = vm.find(spec.name);
        if (it == vm.end() || it->second.defaulted()) continue;
        spec.set(p, parseValue(spec, it->second.as<std::string>()));
        set.push_back(spec.name);
    }
    return set;
}

std::string parametersToText(const RunParameters& p) {
    std::string text;
    for (const NamedParameter& n : physicsParameters(p))
        text += n.name + " = " + formatValue(n.value) + "\n";
    return text;
}

RunParameters parametersFromText(const std::string& text) {
    RunParameters p;
    std::istringstream in(text);
    po::variables_map vm;
    try {
        po::store(po::parse_config_file(in, parameterOptions("", KeyScope::Stored), false), vm);
        applyOptions(p, vm);
    } catch (const po::error& e) {
        throw std::invalid_argument(std::string("parameter text: ") + e.what());
    }
    return p;
}

std::string parameterTableMarkdown() {
    std::ostringstream md;
    md << "| key | default | unit | meaning |\n|---|---|---|---|\n";
    for (const ParameterSpec& spec : parameterTable()) {
        md << "| `" << spec.name << "` | ";
        if (*spec.default_text)
            md << '`' << spec.default_text << '`';
        else
            md << "(none)";
        md << " | " << spec.unit << " | " << spec.meaning << " |\n";
    }
    return md.str();
}

} // namespace dem
