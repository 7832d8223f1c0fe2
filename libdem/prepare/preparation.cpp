#include "libdem/prepare/preparation.hpp"

#include "libdem/sim/simulation.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace dem {
namespace {

/// Uniform double in [0, 1) from the top 53 bits: the same numbers on every platform.
double uniform01(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

} // namespace

double boxLengthFor(int n, double phi, double diameter_ratio) {
    const int n_small = n / 2;
    const int n_large = n - n_small;
    const double area =
        std::numbers::pi / 4.0 * (n_small + n_large * diameter_ratio * diameter_ratio);
    return std::sqrt(area / phi);
}

Particles placeRandomly(int n, double box_length, double diameter_ratio, std::uint64_t seed) {
    Particles p;
    p.resize(static_cast<std::size_t>(n));
    std::mt19937_64 rng(seed);
    const int n_small = n / 2;
    for (int i = 0; i < n; ++i) {
        const bool small = i < n_small;
        const double d = small ? 1.0 : diameter_ratio;
        p.id[i] = i + 1;
        p.type[i] = small ? 1 : 2;
        p.radius[i] = 0.5 * d;
        p.mass[i] = d * d; // m proportional to area, m0 = 1 for d0 = 1
        p.x[i] = uniform01(rng) * box_length;
        p.y[i] = uniform01(rng) * box_length;
    }
    return p;
}

PreparedState prepare(const PreparationSettings& s, const ContactParameters& contact,
                      const std::function<void(std::int64_t, double)>& progress) {
    if (!(s.phi > 0.0 && s.phi < 1.0))
        throw std::invalid_argument("phi = " + std::to_string(s.phi) + " must lie in (0, 1)");
    if (s.n < 2) throw std::invalid_argument("N = " + std::to_string(s.n) + " must be >= 2");
    PreparedState out;
    out.box_length = boxLengthFor(s.n, s.phi, s.diameter_ratio);
    ContactParameters repulsive = contact;
    repulsive.attraction = 0.0;
    SimulationSettings settings;
    settings.skin = s.skin;
    settings.drag = s.drag;
    Simulation sim(placeRandomly(s.n, out.box_length, s.diameter_ratio, s.seed),
                   LeesEdwardsBox(out.box_length, out.box_length, 0.0, s.dt), repulsive, settings);
    sim.setup(false);
    double ke = sim.kineticEnergyPerParticle();
    std::int64_t step = 0;
    // Placement starts at rest, where the kinetic energy is small but the forces are not balanced:
    // the system is relaxed once the kinetic energy is below the threshold *and falling* (or
    // exactly zero: no force acts at all).
    bool relaxed = false;
    while (!relaxed && step < s.max_steps) {
        const double previous = ke;
        sim.step(false);
        ++step;
        ke = sim.kineticEnergyPerParticle();
        if (!std::isfinite(ke))
            throw std::runtime_error(
                "preparation: kinetic energy became non-finite at relaxation step " +
                std::to_string(step));
        relaxed = ke < s.ke_threshold && (ke < previous || ke == 0.0);
        if (progress && step % 1000 == 0) progress(step, ke);
    }
    if (!relaxed) {
        std::ostringstream m;
        m << "preparation: kinetic energy per particle " << ke << " still above " << s.ke_threshold
          << " after relax-max-steps = " << s.max_steps;
        throw std::runtime_error(m.str());
    }
    out.relaxation_steps = step;
    out.kinetic_energy_per_particle = ke;
    out.history = sim.exportHistory();
    out.particles = sim.particles();
    Particles& p = out.particles;
    std::fill(p.vx.begin(), p.vx.end(), 0.0);
    std::fill(p.vy.begin(), p.vy.end(), 0.0);
    std::fill(p.omega.begin(), p.omega.end(), 0.0);
    std::fill(p.fx.begin(), p.fx.end(), 0.0);
    std::fill(p.fy.begin(), p.fy.end(), 0.0);
    std::fill(p.torque.begin(), p.torque.end(), 0.0);
    return out;
}

} // namespace dem
