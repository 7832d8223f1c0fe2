#include "libanalysis/profile/shear_profile.hpp"

#include "libdem/core/lees_edwards_box.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace dem::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void scale(StressTensor& t, double factor) {
    t.xx *= factor;
    t.xy *= factor;
    t.yx *= factor;
    t.yy *= factor;
}

/// The index of each id in a frame's particles (stored in ascending id order).
std::size_t indexOf(const Particles& p, std::int64_t id) {
    if (!p.id.empty()) { // ids consecutive from the first, the usual case
        const std::int64_t k = id - p.id.front();
        if (k >= 0 && static_cast<std::size_t>(k) < p.size() &&
            p.id[static_cast<std::size_t>(k)] == id)
            return static_cast<std::size_t>(k);
    }
    const auto it = std::lower_bound(p.id.begin(), p.id.end(), id);
    if (it == p.id.end() || *it != id)
        throw std::invalid_argument("a pair names particle " + std::to_string(id) +
                                    ", which the frame does not hold");
    return static_cast<std::size_t>(it - p.id.begin());
}

/// The sums of each node's spreading into each cell: out[k][q] = sum over line nodes a of
/// cell weight (a - k per_cell) times dep[a][q], where component `momentum` (if any) of a node
/// seen through image t adds t u times its component 0 (the mass): the image moves with v_x + t u.
template <std::size_t F>
void cellSums(const std::vector<std::array<double, F>>& dep, const KernelTables& t,
              const std::vector<LineNode>& line, std::size_t cells, std::size_t per_cell,
              int momentum, double u, std::vector<std::array<double, F>>& out) {
    out.assign(cells, {});
    const std::size_t taps = t.cell.size();
    for (std::size_t k = 0; k < cells; ++k) {
        std::array<double, F> acc{};
        const LineNode* ln = line.data() + k * per_cell;
        for (std::size_t j = 0; j < taps; ++j) {
            const double w = t.cell[j];
            const auto& d = dep[ln[j].node];
            for (std::size_t q = 0; q < F; ++q)
                acc[q] += w * d[q];
            if (momentum >= 0)
                acc[static_cast<std::size_t>(momentum)] += w * ln[j].image * u * d[0];
        }
        out[k] = acc;
    }
}

/// V_x at the particles from the nodes' mass and momentum: the point sums at each node (line
/// nodes -reach .. nodes - 1 + reach in `line`), interpolated linearly to each particle.
void velocityFromNodes(const Particles& p, const FineGrid& fine, const KernelTables& t,
                       const std::vector<LineNode>& line, const std::vector<double>& dm,
                       const std::vector<double>& dmv, double u, std::vector<double>& out) {
    const std::size_t nodes = fine.nodes, taps = t.point.size();
    // The line nodes -reach .. nodes - 1 + reach, the images' momentum shifted by their image.
    std::vector<double> pm(line.size()), pmv(line.size());
    for (std::size_t j = 0; j < line.size(); ++j) {
        pm[j] = dm[line[j].node];
        pmv[j] = dmv[line[j].node] + line[j].image * u * pm[j];
    }
    std::vector<double> mass(nodes), momentum(nodes);
    for (std::size_t a = 0; a < nodes; ++a) {
        // source line node a - m, m = -reach .. reach, is line index a + reach - m; psi is even.
        double r = 0.0, j = 0.0;
        const double *wm = pm.data() + a, *wv = pmv.data() + a;
        for (std::size_t i = 0; i < taps; ++i) {
            r += t.point[i] * wm[i];
            j += t.point[i] * wv[i];
        }
        mass[a] = r;
        momentum[a] = j;
    }
    out.assign(p.size(), kNaN);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double r = 0.0, j = 0.0;
        depositPoint(fine, p.y[i], [&](std::size_t a, std::int64_t image, double w) {
            r += w * mass[a];
            j += w * (momentum[a] + static_cast<double>(image) * u * mass[a]);
        });
        if (r > 0.0) out[i] = j / r;
    }
}

} // namespace

ShearProfile::ShearProfile(double width, std::size_t cells)
    : kernel_(width), requested_cells_(cells) {}

void ShearProfile::prepare(const FrameWindow&) {
    frames_ = pair_frames_ = particles_ = 0;
    shear_velocity_ = 0.0;
}

void ShearProfile::frame(const Frame& f, double) {
    const Particles& p = f.particles;
    const std::size_t n = p.size();
    if (frames_ == 0) {
        const double h_max = 0.5 * kernel_.width();
        const std::size_t cells =
            requested_cells_ > 0
                ? requested_cells_
                : static_cast<std::size_t>(std::max(1.0, std::ceil(f.ly / h_max * (1.0 - 1e-12))));
        grid_ = {f.ylo, f.ly, cells};
        lx_ = f.lx;
        for (auto* v : {&rho_, &jx_, &phi_, &number_, &omega_, &tau2_})
            v->assign(cells, 0.0);
        contact_.assign(cells, StressTensor{});
        kinetic_.assign(cells, StressTensor{});
        fine_ = FineGrid::of(grid_, kernel_.width());
        tables_ = KernelTables(kernel_, fine_);
        const auto per = static_cast<std::int64_t>(fine_.per_cell);
        cell_line_ = lineNodes(fine_, tables_.cell_first,
                               static_cast<std::int64_t>(cells - 1) * per + tables_.cell_first +
                                   static_cast<std::int64_t>(tables_.cell.size()) - 1);
        point_line_ = lineNodes(fine_, -tables_.reach,
                                static_cast<std::int64_t>(fine_.nodes) - 1 + tables_.reach);
    } else if (f.ylo != grid_.ylo || f.ly != grid_.ly || f.lx != lx_) {
        throw std::invalid_argument("the box of frame step " + std::to_string(f.step) +
                                    " differs from the first frame's");
    }
    const double u = f.shear_velocity;
    const double per_cell = 1.0 / (lx_ * grid_.spacing()); // a cell average per unit area
    const std::size_t cells = grid_.cells, nodes = fine_.nodes;

    // Particle quantities to the nodes; a node seen through image t holds the particle as an
    // image -t of it, moving with v_x - t u.
    particle_nodes_.assign(nodes, {});
    for (std::size_t i = 0; i < n; ++i) {
        const double m = p.mass[i], area = std::numbers::pi * p.radius[i] * p.radius[i];
        const double vx = p.vx[i], om = p.omega[i], t2 = p.torque[i] * p.torque[i];
        depositPoint(fine_, p.y[i], [&](std::size_t a, std::int64_t image, double w) {
            auto& d = particle_nodes_[a];
            d[0] += m * w;
            d[1] += m * (vx - static_cast<double>(image) * u) * w;
            d[2] += area * w;
            d[3] += w;
            d[4] += om * w;
            d[5] += t2 * w;
        });
    }

    // Kinetic stress about the frame's own V_x at each particle (the velocity of the image
    // shifts as V_x does, so dv needs no image term).
    node_mass_.resize(nodes);
    node_momentum_.resize(nodes);
    for (std::size_t a = 0; a < nodes; ++a) {
        node_mass_[a] = particle_nodes_[a][0];
        node_momentum_[a] = particle_nodes_[a][1];
    }
    velocityFromNodes(p, fine_, tables_, point_line_, node_mass_, node_momentum_, u, v_at_);
    kinetic_nodes_.assign(nodes, {});
    for (std::size_t i = 0; i < n; ++i) {
        const double dx = p.vx[i] - v_at_[i], dy = p.vy[i], m = p.mass[i];
        const double sxx = -m * dx * dx, sxy = -m * dx * dy, syy = -m * dy * dy;
        depositPoint(fine_, p.y[i], [&](std::size_t a, std::int64_t, double w) {
            auto& d = kinetic_nodes_[a];
            d[0] += sxx * w;
            d[1] += sxy * w;
            d[2] += syy * w;
        });
    }

    // Contact stress along each pair's branch vector, from r_i to the image of r_j = r_i - r.
    if (f.pairs) {
        contact_nodes_.assign(nodes, {});
        LeesEdwardsBox box(f.lx, f.ly, 0.0, 1.0);
        box.setOrigin(f.xlo, f.ylo);
        box.setReference(0, f.offset, 0.0);
        for (const FramePair& pair : *f.pairs) {
            const std::size_t i = indexOf(p, pair.id_i), j = indexOf(p, pair.id_j);
            const Separation sep = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
            const double rx = sep.dx, ry = sep.dy, dist = std::sqrt(rx * rx + ry * ry);
            if (!(dist > 0.0))
                throw std::invalid_argument("the pair " + std::to_string(pair.id_i) + "-" +
                                            std::to_string(pair.id_j) + " has no separation");
            const double fn = (pair.normal_conservative + pair.normal_dissipative) / dist;
            const double fx = fn * rx + pair.tangential_x, fy = fn * ry + pair.tangential_y;
            const double s[4] = {-rx * fx, -rx * fy, -ry * fx, -ry * fy}; // s(a,b) = -r_a F_b
            depositSegment(fine_, p.y[i], -ry, [&](std::size_t a, std::int64_t, double w) {
                auto& d = contact_nodes_[a];
                for (int q = 0; q < 4; ++q)
                    d[q] += s[q] * w;
            });
        }
        std::vector<std::array<double, 4>> out;
        cellSums(contact_nodes_, tables_, cell_line_, cells, fine_.per_cell, -1, u, out);
        for (std::size_t k = 0; k < cells; ++k) {
            contact_[k].xx += per_cell * out[k][0];
            contact_[k].xy += per_cell * out[k][1];
            contact_[k].yx += per_cell * out[k][2];
            contact_[k].yy += per_cell * out[k][3];
        }
        ++pair_frames_;
    }

    std::vector<std::array<double, 6>> dens;
    cellSums(particle_nodes_, tables_, cell_line_, cells, fine_.per_cell, 1, u, dens);
    std::vector<std::array<double, 3>> kin;
    cellSums(kinetic_nodes_, tables_, cell_line_, cells, fine_.per_cell, -1, u, kin);
    for (std::size_t k = 0; k < cells; ++k) {
        rho_[k] += per_cell * dens[k][0];
        jx_[k] += per_cell * dens[k][1];
        phi_[k] += per_cell * dens[k][2];
        number_[k] += per_cell * dens[k][3];
        omega_[k] += per_cell * dens[k][4];
        tau2_[k] += per_cell * dens[k][5];
        kinetic_[k].xx += per_cell * kin[k][0];
        kinetic_[k].xy += per_cell * kin[k][1];
        kinetic_[k].yx += per_cell * kin[k][1];
        kinetic_[k].yy += per_cell * kin[k][2];
    }
    shear_velocity_ += u;
    particles_ = n;
    ++frames_;
}

void ShearProfile::conclude() {
    if (frames_ == 0) return;
    const double inv = 1.0 / static_cast<double>(frames_);
    for (auto* v : {&rho_, &jx_, &phi_, &number_, &omega_, &tau2_})
        for (double& x : *v)
            x *= inv;
    for (auto& s : contact_)
        scale(s, inv);
    for (auto& s : kinetic_)
        scale(s, inv);
    shear_velocity_ *= inv;
    const std::size_t cells = grid_.cells;
    vx_.assign(cells, kNaN);
    tau_rms_.assign(cells, kNaN);
    std::vector<double> spin(cells, kNaN);
    for (std::size_t k = 0; k < cells; ++k) {
        if (rho_[k] > 0.0) vx_[k] = jx_[k] / rho_[k];
        if (number_[k] > 0.0) {
            spin[k] = omega_[k] / number_[k];
            tau_rms_[k] = std::sqrt(tau2_[k] / number_[k]);
        }
    }
    omega_ = std::move(spin);
    // Central differences; beyond the ends V_x continues as V_x(y +- ly) = V_x(y) +- u.
    rate_.assign(cells, kNaN);
    const double h = grid_.spacing(), u = shear_velocity_;
    for (std::size_t k = 0; k < cells; ++k) {
        const double up = k + 1 < cells ? vx_[k + 1] : vx_[0] + u;
        const double down = k > 0 ? vx_[k - 1] : vx_[cells - 1] - u;
        rate_[k] = (up - down) / (2.0 * h);
    }
}

std::vector<double> velocityAtParticles(const Frame& f, const GaussianKernel& kernel,
                                        const FineGrid& fine) {
    const Particles& p = f.particles;
    const double u = f.shear_velocity;
    std::vector<double> dm(fine.nodes, 0.0), dmv(fine.nodes, 0.0);
    for (std::size_t i = 0; i < p.size(); ++i)
        depositPoint(fine, p.y[i], [&](std::size_t a, std::int64_t image, double w) {
            dm[a] += p.mass[i] * w;
            dmv[a] += p.mass[i] * (p.vx[i] - static_cast<double>(image) * u) * w;
        });
    const KernelTables tables(kernel, fine);
    const auto line =
        lineNodes(fine, -tables.reach, static_cast<std::int64_t>(fine.nodes) - 1 + tables.reach);
    std::vector<double> out;
    velocityFromNodes(p, fine, tables, line, dm, dmv, u, out);
    return out;
}

double relativeSpread(const std::vector<double>& field) {
    if (field.empty()) return kNaN;
    const double nd = static_cast<double>(field.size());
    const double mean = std::accumulate(field.begin(), field.end(), 0.0) / nd;
    double var = 0.0;
    for (double x : field)
        var += (x - mean) * (x - mean);
    return std::sqrt(var / nd) / std::fabs(mean);
}

double bandWidth(const std::vector<double>& v, double h, double jump, double fraction) {
    const std::size_t n = v.size();
    if (n == 0 || !(jump != 0.0) || !std::isfinite(jump)) return kNaN;
    const double sign = jump > 0.0 ? 1.0 : -1.0, target = fraction * std::fabs(jump);
    auto at = [&](std::size_t k) { // V_x continued above the box, sign-adjusted
        return sign * (v[k % n] + static_cast<double>(k / n) * jump);
    };
    double best = kNaN;
    for (std::size_t k0 = 0; k0 < n; ++k0) {
        double before = 0.0;
        for (std::size_t m = 1; m <= n; ++m) {
            const double rise = at(k0 + m) - at(k0);
            if (rise >= target) {
                const double w =
                    (static_cast<double>(m - 1) + (target - before) / (rise - before)) * h;
                if (!(w >= best)) best = w;
                break;
            }
            before = rise;
        }
    }
    return best;
}

} // namespace dem::analysis
