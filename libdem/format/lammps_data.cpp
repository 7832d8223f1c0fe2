#include "libdem/format/lammps_data.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace dem {
namespace {

std::string trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return {};
    const auto e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

std::vector<std::string> words(const std::string& s) {
    std::istringstream in(s);
    std::vector<std::string> w;
    for (std::string t; in >> t;)
        w.push_back(t);
    return w;
}

struct Parser {
    std::string path;
    int line_no = 0;
    [[noreturn]] void fail(const std::string& what) const {
        throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + what);
    }
    double number(const std::string& w) const {
        std::size_t used = 0;
        double v = 0.0;
        try {
            v = std::stod(w, &used);
        } catch (const std::exception&) {
            fail("'" + w + "' is not a number");
        }
        if (used != w.size()) fail("'" + w + "' is not a number");
        if (!std::isfinite(v)) fail("'" + w + "' is not finite");
        return v;
    }
    std::int64_t integer(const std::string& w) const {
        const double v = number(w);
        if (v != std::floor(v) || std::fabs(v) > 9.0e15) fail("'" + w + "' is not an integer");
        return static_cast<std::int64_t>(v);
    }
};

} // namespace

double lammpsMass(double density, double radius) {
    return 4.0 * std::numbers::pi / 3.0 * radius * radius * radius * density;
}
double lammpsDensity(double mass, double radius) {
    return mass / (4.0 * std::numbers::pi / 3.0 * radius * radius * radius);
}

LammpsData readLammpsData(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path + ": cannot open the LAMMPS data file");
    Parser ps{path};
    LammpsData d;
    std::int64_t n_atoms = -1;
    bool have_x = false, have_y = false;
    std::string line;
    std::getline(in, line); // title line
    ps.line_no = 1;
    std::string section;
    struct AtomRow {
        std::int64_t id;
        int type;
        double diameter, density, x, y;
    };
    std::vector<AtomRow> atoms;
    std::map<std::int64_t, std::array<double, 3>> velocities;
    while (std::getline(in, line)) {
        ++ps.line_no;
        std::string body = trim(line.substr(0, line.find('#')));
        if (body.empty()) continue;
        std::vector<std::string> w = words(body);
        const bool is_keyword = std::isalpha(static_cast<unsigned char>(body[0]));
        if (is_keyword) {
            section = w[0];
            if (section != "Atoms" && section != "Velocities")
                ps.fail("section '" + section +
                        "' is not supported (atom_style sphere: Atoms, Velocities)");
            if (section == "Atoms") {
                const auto hash = line.find('#');
                if (hash != std::string::npos && trim(line.substr(hash + 1)) != "sphere")
                    ps.fail("Atoms section is '" + trim(line.substr(hash + 1)) +
                            "', need atom_style sphere");
            }
            if (n_atoms < 0) ps.fail("section '" + section + "' before the 'atoms' count");
            continue;
        }
        if (section.empty()) {
            // Header keywords follow their numbers.
            if (w.size() == 2 && w[1] == "atoms") {
                n_atoms = ps.integer(w[0]);
                if (n_atoms < 2) ps.fail("need at least 2 atoms, file says " + w[0]);
            } else if (w.size() == 3 && w[1] == "atom" && w[2] == "types") {
                ps.integer(w[0]);
            } else if (w.size() == 4 && w[2] == "xlo" && w[3] == "xhi") {
                d.xlo = ps.number(w[0]);
                d.xhi = ps.number(w[1]);
                have_x = true;
            } else if (w.size() == 4 && w[2] == "ylo" && w[3] == "yhi") {
                d.ylo = ps.number(w[0]);
                d.yhi = ps.number(w[1]);
                have_y = true;
            } else if (w.size() == 4 && w[2] == "zlo" && w[3] == "zhi") {
                d.zlo = ps.number(w[0]);
                d.zhi = ps.number(w[1]);
            } else if (w.size() == 6 && w[3] == "xy" && w[4] == "xz" && w[5] == "yz") {
                d.xy = ps.number(w[0]);
                if (ps.number(w[1]) != 0.0 || ps.number(w[2]) != 0.0)
                    ps.fail("xz and yz tilts must be 0 in 2D");
            } else if (w.size() >= 2 &&
                       (w.back() == "types" || w.back() == "bonds" || w.back() == "angles")) {
                if (w.back() != "types" && ps.integer(w[0]) != 0)
                    ps.fail("bonds and angles are not supported");
            } else {
                ps.fail("unrecognised header line '" + body + "'");
            }
            continue;
        }
        if (section == "Atoms") {
            if (w.size() != 7 && w.size() != 10)
                ps.fail("Atoms row needs 7 or 10 columns (id type diameter density x y z [ix iy "
                        "iz]), found " +
                        std::to_string(w.size()));
            AtomRow a{ps.integer(w[0]), static_cast<int>(ps.integer(w[1])),
                      ps.number(w[2]),  ps.number(w[3]),
                      ps.number(w[4]),  ps.number(w[5])};
            if (!(a.diameter > 0.0)) ps.fail("atom " + w[0] + ": diameter must be > 0");
            if (!(a.density > 0.0)) ps.fail("atom " + w[0] + ": density must be > 0");
            atoms.push_back(a);
        } else {
            if (w.size() != 7)
                ps.fail("Velocities row needs 7 columns (id vx vy vz wx wy wz), found " +
                        std::to_string(w.size()));
            const std::int64_t id = ps.integer(w[0]);
            if (!velocities
                     .emplace(id, std::array<double, 3>{ps.number(w[1]), ps.number(w[2]),
                                                        ps.number(w[6])})
                     .second)
                ps.fail("atom " + w[0] + " has two Velocities rows");
        }
    }
    if (n_atoms < 0)
        throw std::runtime_error(path +
                                 ": no 'atoms' count in the header (not a LAMMPS data file?)");
    if (!have_x || !have_y)
        throw std::runtime_error(path + ": box bounds 'xlo xhi' and 'ylo yhi' are required");
    if (!(d.xhi > d.xlo) || !(d.yhi > d.ylo))
        throw std::runtime_error(path + ": box has non-positive extent");
    if (static_cast<std::int64_t>(atoms.size()) != n_atoms)
        throw std::runtime_error(path + ": header says " + std::to_string(n_atoms) +
                                 " atoms, Atoms section has " + std::to_string(atoms.size()));
    if (!velocities.empty() && static_cast<std::int64_t>(velocities.size()) != n_atoms)
        throw std::runtime_error(path + ": Velocities section has " +
                                 std::to_string(velocities.size()) + " rows for " +
                                 std::to_string(n_atoms) + " atoms");
    std::sort(atoms.begin(), atoms.end(),
              [](const AtomRow& a, const AtomRow& b) { return a.id < b.id; });
    for (std::size_t k = 1; k < atoms.size(); ++k)
        if (atoms[k].id == atoms[k - 1].id)
            throw std::runtime_error(path + ": atom id " + std::to_string(atoms[k].id) +
                                     " appears twice");
    d.has_velocities = !velocities.empty();
    Particles& p = d.particles;
    p.resize(atoms.size());
    for (std::size_t k = 0; k < atoms.size(); ++k) {
        const AtomRow& a = atoms[k];
        p.id[k] = a.id;
        p.type[k] = a.type;
        p.radius[k] = 0.5 * a.diameter;
        p.mass[k] = lammpsMass(a.density, p.radius[k]);
        p.x[k] = a.x;
        p.y[k] = a.y;
        if (d.has_velocities) {
            auto it = velocities.find(a.id);
            if (it == velocities.end())
                throw std::runtime_error(path + ": atom " + std::to_string(a.id) +
                                         " has no Velocities row");
            p.vx[k] = it->second[0];
            p.vy[k] = it->second[1];
            p.omega[k] = it->second[2];
        }
    }
    return d;
}

void writeLammpsData(std::ostream& out, const Particles& p, double xlo, double ylo, double lx,
                     double ly, double offset, const std::string& title) {
    double tilt = offset;
    if (tilt >= 0.5 * lx) tilt -= lx;
    std::vector<std::size_t> order(p.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
    int types = 1;
    for (int t : p.type)
        types = std::max(types, t);
    out.precision(std::numeric_limits<double>::max_digits10);
    out << title << "\n\n"
        << p.size() << " atoms\n"
        << types << " atom types\n\n"
        << xlo << " " << xlo + lx << " xlo xhi\n"
        << ylo << " " << ylo + ly << " ylo yhi\n"
        << -0.5 << " " << 0.5 << " zlo zhi\n"
        << tilt << " " << 0.0 << " " << 0.0 << " xy xz yz\n\n"
        << "Atoms # sphere\n\n";
    for (std::size_t i : order)
        out << p.id[i] << " " << p.type[i] << " " << 2.0 * p.radius[i] << " "
            << lammpsDensity(p.mass[i], p.radius[i]) << " " << p.x[i] << " " << p.y[i]
            << " 0 0 0 0\n";
    out << "\nVelocities\n\n";
    for (std::size_t i : order)
        out << p.id[i] << " " << p.vx[i] << " " << p.vy[i] << " 0 0 0 " << p.omega[i] << "\n";
}

} // namespace dem
