#include "libanalysis/profile/shear_profile.hpp"

#include "libdem/core/lees_edwards_box.hpp"

// Eigen stays inside this file: its types never cross into code compiled with other
// vectorisation flags (an Eigen fixed-size matrix is aligned by the flags of each translation
// unit, so sharing one between an AVX-512 and an SSE2 object misaligns it).
#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace dem::analysis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// t += fraction * m, with t(a, b) = m(a, b).
void add(StressTensor& t, const Eigen::Matrix2d& m, double fraction) {
    t.xx += fraction * m(0, 0);
    t.xy += fraction * m(0, 1);
    t.yx += fraction * m(1, 0);
    t.yy += fraction * m(1, 1);
}

void scale(StressTensor& t, double factor) {
    t.xx *= factor;
    t.xy *= factor;
    t.yx *= factor;
    t.yy *= factor;
}

/// The index of each id in a frame's particles (stored in ascending id order).
std::size_t indexOf(const Particles& p, std::int64_t id) {
    const auto it = std::lower_bound(p.id.begin(), p.id.end(), id);
    if (it == p.id.end() || *it != id)
        throw std::invalid_argument("a pair names particle " + std::to_string(id) +
                                    ", which the frame does not hold");
    return static_cast<std::size_t>(it - p.id.begin());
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
    } else if (f.ylo != grid_.ylo || f.ly != grid_.ly || f.lx != lx_) {
        throw std::invalid_argument("the box of frame step " + std::to_string(f.step) +
                                    " differs from the first frame's");
    }
    const double u = f.shear_velocity;
    const double per_cell = 1.0 / (lx_ * grid_.spacing()); // a cell average per unit area
    const double c = kernel_.cutoff();

    // Particle densities: the fraction of each particle's kernel in each cell.
    auto spreadParticle = [&](std::size_t i, const auto& add) {
        const double yi = p.y[i];
        spreadOverCells(
            grid_, yi - c, yi + c, [&](double y) { return kernel_.cumulative(y - yi); }, add);
    };
    for (std::size_t i = 0; i < n; ++i) {
        const double m = p.mass[i], area = std::numbers::pi * p.radius[i] * p.radius[i];
        spreadParticle(i, [&](std::size_t k, std::int64_t image, double fraction) {
            const double w = fraction * per_cell;
            rho_[k] += m * w;
            jx_[k] += m * (p.vx[i] - static_cast<double>(image) * u) * w;
            phi_[k] += area * w;
            number_[k] += w;
            omega_[k] += p.omega[i] * w;
            tau2_[k] += p.torque[i] * p.torque[i] * w;
        });
    }

    // Kinetic stress about the frame's own V_x at each particle (the velocity of the image
    // shifts as V_x does, so dv needs no image term).
    const std::vector<double> v_at = velocityAtParticles(f, kernel_);
    for (std::size_t i = 0; i < n; ++i) {
        const Eigen::Vector2d dv(p.vx[i] - v_at[i], p.vy[i]);
        const Eigen::Matrix2d s = -p.mass[i] * per_cell * (dv * dv.transpose());
        spreadParticle(i, [&](std::size_t k, std::int64_t, double fraction) {
            add(kinetic_[k], s, fraction);
        });
    }

    // Contact stress along each pair's branch vector, from r_i (s = 0) to the image of r_j.
    if (f.pairs) {
        LeesEdwardsBox box(f.lx, f.ly, 0.0, 1.0);
        box.setOrigin(f.xlo, f.ylo);
        box.setReference(0, f.offset, 0.0);
        for (const FramePair& pair : *f.pairs) {
            const std::size_t i = indexOf(p, pair.id_i), j = indexOf(p, pair.id_j);
            const Separation sep = box.separation(p.x[i], p.y[i], p.x[j], p.y[j]);
            const Eigen::Vector2d r(sep.dx, sep.dy);
            const double dist = r.norm();
            if (!(dist > 0.0))
                throw std::invalid_argument("the pair " + std::to_string(pair.id_i) + "-" +
                                            std::to_string(pair.id_j) + " has no separation");
            const Eigen::Vector2d force =
                (pair.normal_conservative + pair.normal_dissipative) / dist * r +
                Eigen::Vector2d(pair.tangential_x, pair.tangential_y);
            const Eigen::Matrix2d s = -per_cell * (r * force.transpose()); // s(a,b) = -r_a F_b
            const double yi = p.y[i], ry = sep.dy;
            spreadOverCells(
                grid_, yi - c - std::max(0.0, ry), yi + c - std::min(0.0, ry),
                [&](double y) { return kernel_.lineCumulative(y - yi, ry); },
                [&](std::size_t k, std::int64_t, double fraction) {
                    add(contact_[k], s, fraction);
                });
        }
        ++pair_frames_;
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

std::vector<double> velocityAtParticles(const Frame& f, const GaussianKernel& kernel) {
    const Particles& p = f.particles;
    const std::size_t n = p.size();
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return p.y[a] < p.y[b] || (p.y[a] == p.y[b] && a < b);
    });
    std::vector<double> ys(n);
    for (std::size_t m = 0; m < n; ++m)
        ys[m] = p.y[order[m]];
    const double c = kernel.cutoff(), u = f.shear_velocity;
    const auto images = static_cast<int>(std::ceil(c / f.ly));
    std::vector<double> out(n, kNaN);
    for (std::size_t i = 0; i < n; ++i) {
        double mass = 0.0, momentum = 0.0;
        for (int t = -images; t <= images; ++t) {
            // Image t of j sits at y_j + t ly and moves with v_x + t u.
            const double shift = static_cast<double>(t) * f.ly;
            const auto lo = std::lower_bound(ys.begin(), ys.end(), p.y[i] - c - shift);
            const auto hi = std::upper_bound(lo, ys.end(), p.y[i] + c - shift);
            for (auto it = lo; it != hi; ++it) {
                const std::size_t j = order[static_cast<std::size_t>(it - ys.begin())];
                const double w = p.mass[j] * kernel.density(p.y[i] - (p.y[j] + shift));
                mass += w;
                momentum += w * (p.vx[j] + static_cast<double>(t) * u);
            }
        }
        if (mass > 0.0) out[i] = momentum / mass;
    }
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
