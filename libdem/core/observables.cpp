#include "libdem/core/observables.hpp"

#include "libdem/core/particles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dem {

const std::vector<std::string>& observableNames() {
    static const std::vector<std::string> names = {"strain",
                                                   "shear_stress",
                                                   "shear_stress_repulsive",
                                                   "shear_stress_attractive",
                                                   "shear_stress_dissipative",
                                                   "shear_stress_tangential",
                                                   "shear_stress_kinetic",
                                                   "pressure",
                                                   "pressure_repulsive",
                                                   "pressure_attractive",
                                                   "pressure_dissipative",
                                                   "pressure_tangential",
                                                   "pressure_kinetic",
                                                   "normal_stress_difference",
                                                   "coordination",
                                                   "torque_rms",
                                                   "mean_spin_ratio",
                                                   "torque_sign_correlation",
                                                   "kinetic_energy",
                                                   "fluctuating_kinetic_energy",
                                                   "rotational_energy",
                                                   "max_overlap"};
    return names;
}

std::vector<double> flatten(const Observables& o) {
    std::vector<double> v = {o.strain, o.total.xy};
    for (const auto& s : o.part)
        v.push_back(s.xy);
    v.push_back(o.kinetic.xy);
    v.push_back(o.total.pressure());
    for (const auto& s : o.part)
        v.push_back(s.pressure());
    v.push_back(o.kinetic.pressure());
    v.push_back(o.total.xx - o.total.yy);
    v.insert(v.end(),
             {o.coordination, o.torque_rms, o.mean_spin_ratio, o.torque_sign_correlation,
              o.kinetic_energy, o.fluctuating_kinetic_energy, o.rotational_energy, o.max_overlap});
    return v;
}

ParticleSums particleSums(const Particles& p, double ylo, double ly, double area, int bins,
                          const std::uint32_t* visit) {
    auto at = [visit](std::size_t m) -> std::size_t { return visit ? visit[m] : m; };
    const std::size_t n = p.size();
    bins = std::max(1, bins);
    std::vector<double> bin_mass(bins, 0.0), bin_momentum(bins, 0.0);
    auto binOf = [&](double y) {
        return std::clamp(static_cast<int>(std::floor((y - ylo) / ly * bins)), 0, bins - 1);
    };
    for (std::size_t m = 0; m < n; ++m) {
        const std::size_t i = at(m);
        const int b = binOf(p.y[i]);
        bin_mass[b] += p.mass[i];
        bin_momentum[b] += p.mass[i] * p.vx[i];
    }
    // The sums run in local variables, which nothing else can alias: kept in registers, not
    // stored and reloaded per particle (the same additions in the same order).
    double spin_sum = 0.0, torque_sq = 0.0;
    double kinetic_xx = 0.0, kinetic_yy = 0.0, kinetic_xy = 0.0;
    double kinetic_energy = 0.0, fluctuating_energy = 0.0, rotational_energy = 0.0;
    for (std::size_t visited = 0; visited < n; ++visited) {
        const std::size_t i = at(visited);
        const int b = binOf(p.y[i]);
        const double dvx = p.vx[i] - bin_momentum[b] / bin_mass[b];
        const double dvy = p.vy[i];
        const double m = p.mass[i];
        kinetic_xx += m * dvx * dvx;
        kinetic_yy += m * dvy * dvy;
        kinetic_xy += m * dvx * dvy;
        kinetic_energy += 0.5 * m * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
        fluctuating_energy += 0.5 * m * (dvx * dvx + dvy * dvy);
        rotational_energy += 0.5 * diskInertia(m, p.radius[i]) * p.omega[i] * p.omega[i];
        spin_sum += p.omega[i];
        torque_sq += p.torque[i] * p.torque[i];
    }
    const double inv_area = 1.0 / area;
    ParticleSums s;
    s.kinetic.xx = kinetic_xx * -inv_area;
    s.kinetic.yy = kinetic_yy * -inv_area;
    s.kinetic.xy = kinetic_xy * -inv_area;
    s.kinetic.yx = s.kinetic.xy;
    s.kinetic_energy = kinetic_energy;
    s.fluctuating_kinetic_energy = fluctuating_energy;
    s.rotational_energy = rotational_energy;
    s.spin_sum = spin_sum;
    s.torque_sq = torque_sq;
    return s;
}

void completeSample(Observables& o, const ParticleSums& sums, std::size_t particles,
                    double contact_ends, double rate) {
    o.kinetic = sums.kinetic;
    o.kinetic_energy = sums.kinetic_energy;
    o.fluctuating_kinetic_energy = sums.fluctuating_kinetic_energy;
    o.rotational_energy = sums.rotational_energy;
    o.total = o.kinetic;
    for (const StressTensor& s : o.part) {
        o.total.xx += s.xx;
        o.total.yy += s.yy;
        o.total.xy += s.xy;
        o.total.yx += s.yx;
    }
    const double nd = static_cast<double>(particles);
    o.coordination = contact_ends / nd;
    o.torque_rms = std::sqrt(sums.torque_sq / nd);
    o.mean_spin_ratio = rate != 0.0 ? (sums.spin_sum / nd) / (-0.5 * rate)
                                    : std::numeric_limits<double>::quiet_NaN();
}

} // namespace dem
