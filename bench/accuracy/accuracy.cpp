// What accuracy costs in time: the experiments behind docs/accuracy.md. Each section prints a CSV
// table (a `# section` line, a header, rows) on standard output; bench/accuracy/report.py turns
// them into the report and its plot. Run through bench/accuracy/run.sh.
//
//   dem-bench-accuracy [--quick]
//
// Sections: collision (binary spring-dashpot collision against the closed form), energy (drift of
// an undamped frictionless system), timestep (sheared observables against a dt = 2.5e-4
// reference), skin (rebuilds and cost), size (statistical error of sigma_xy against N).
#include "libdem/engine/sim/simulation.hpp"
#include "libdem/protocol/preparation.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t0) {
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

dem::Particles twoDisks(double v, double gap) {
    dem::Particles p;
    p.resize(2);
    for (int i = 0; i < 2; ++i) {
        p.id[i] = i + 1;
        p.type[i] = 1;
        p.radius[i] = 0.5;
        p.mass[i] = 1.0;
        p.y[i] = 10.0;
    }
    p.x[0] = 10.0 - 0.5 * (1.0 + gap);
    p.x[1] = 10.0 + 0.5 * (1.0 + gap);
    p.vx[0] = 0.5 * v;
    p.vx[1] = -0.5 * v;
    return p;
}

/// Head-on collision of two small disks: restitution and contact time (crossings of r = d
/// interpolated linearly within the step) against the linear spring-dashpot closed form. The
/// contact starts at a different phase of the step in each of 32 repetitions; the table gives the
/// mean error over phases (the error of one collision depends on where in a step contact begins).
void collision() {
    std::printf("# collision\ndt,restitution_error,contact_time_error,steps_per_collision\n");
    dem::ContactParameters c;
    c.mu = 0.0;
    const double m_red = 0.5, omega = std::sqrt(c.kn / m_red - 0.25 * c.gamma_n * c.gamma_n);
    const double tc = std::numbers::pi / omega, e = std::exp(-0.5 * c.gamma_n * tc);
    const double v = 0.1;
    for (double dt : {1e-2, 5e-3, 2.5e-3, 1.25e-3, 6.25e-4, 3.125e-4}) {
        double err_e = 0.0, err_t = 0.0;
        const int phases = 32;
        for (int ph = 0; ph < phases; ++ph) {
            const double gap = v * dt * (10.0 + (ph + 0.5) / phases);
            dem::Simulation sim(twoDisks(v, gap), dem::LeesEdwardsBox(20.0, 20.0, 0.0, dt), c, {});
            sim.setup(false);
            double t_in = -1.0, t_out = -1.0, gap_before = gap;
            for (int k = 1; k < static_cast<int>(20.0 / dt) && t_out < 0; ++k) {
                sim.step(false);
                const double g = sim.particles().x[1] - sim.particles().x[0] - 1.0;
                const double t = k * dt;
                if (t_in < 0 && g < 0) t_in = t - dt * g / (g - gap_before);
                if (t_in >= 0 && g >= 0 && gap_before < 0) t_out = t - dt * g / (g - gap_before);
                gap_before = g;
            }
            for (int k = 0; k < 10; ++k)
                sim.step(false);
            const double restitution = (sim.particles().vx[1] - sim.particles().vx[0]) / v;
            err_e += std::fabs(restitution - e) / e / phases;
            err_t += std::fabs(t_out - t_in - tc) / tc / phases;
        }
        std::printf("%.6g,%.6e,%.6e,%d\n", dt, err_e, err_t, static_cast<int>(std::ceil(tc / dt)));
    }
    std::printf(
        "# analytic restitution %.12g, contact time %.12g (kn = 1, gamma_n = 1, m_red = 0.5)\n\n",
        e, tc);
}

/// Elastic energy kn delta^2 / 2 of every overlapping pair, over all pairs: independent of the
/// neighbour list, whose rows are indexed by the simulation's internal storage order, not by the
/// id order of sim.particles().
double potentialEnergy(const dem::Simulation& sim) {
    const dem::Particles& p = sim.particles();
    const double kn = sim.forceField().parameters().kn;
    double u = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const dem::Separation d = sim.box().separation(p.x[i], p.y[i], p.x[j], p.y[j]);
            const double r = std::hypot(d.dx, d.dy), overlap = p.radius[i] + p.radius[j] - r;
            if (overlap > 0) u += 0.5 * kn * overlap * overlap;
        }
    return u;
}

double totalEnergy(const dem::Simulation& sim) {
    const dem::Particles& p = sim.particles();
    double ke = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        ke += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    return ke + potentialEnergy(sim);
}

/// Undamped, frictionless disks at phi = 0.80 with random velocities: energy error per unit time.
void energy(bool quick) {
    std::printf("# energy\ndt,relative_drift_per_time,max_relative_error\n");
    dem::ContactParameters c;
    c.mu = 0.0;
    c.gamma_n = 0.0;
    const int n = quick ? 256 : 1024;
    const double l = dem::boxLengthFor(n, 0.80, 1.4);
    dem::Particles start = dem::placeRandomly(n, l, 1.4, 3);
    // Spread the initial overlaps first with a short damped relaxation, then add velocities.
    {
        dem::SimulationSettings s;
        s.drag = 0.5;
        s.max_overlap_fraction = 0.0;
        dem::Simulation relax(start, dem::LeesEdwardsBox(l, l, 0.0, 2.5e-3), c, s);
        relax.setup(false);
        for (int k = 0; k < 4000; ++k)
            relax.step(false);
        start = relax.particles();
    }
    for (std::size_t i = 0; i < start.size(); ++i) {
        start.vx[i] = 0.05 * std::sin(1.7 * static_cast<double>(i));
        start.vy[i] = 0.05 * std::cos(2.3 * static_cast<double>(i));
    }
    const double duration = quick ? 5.0 : 20.0;
    for (double dt : {1e-2, 5e-3, 2.5e-3, 1.25e-3, 6.25e-4}) {
        dem::Simulation sim(start, dem::LeesEdwardsBox(l, l, 0.0, dt), c, {});
        sim.setup(false);
        const double e0 = totalEnergy(sim);
        double worst = 0.0;
        const int steps = static_cast<int>(duration / dt);
        for (int k = 1; k <= steps; ++k) {
            sim.step(false);
            if (k % 100 == 0) worst = std::max(worst, std::fabs(totalEnergy(sim) - e0) / e0);
        }
        const double drift = std::fabs(totalEnergy(sim) - e0) / e0 / duration;
        std::printf("%.6g,%.6e,%.6e\n", dt, drift, worst);
    }
    std::printf("\n");
}

struct Averages {
    double shear_stress = 0.0, coordination = 0.0, omega = 0.0, ctau = 0.0;
    int samples = 0;
    double wall_per_strain = 0.0;
};

/// Shear from one relaxed configuration with time step dt; averages over strain [from, to],
/// sampled every `every` of strain (the same strain points for every dt).
Averages shearAverages(const dem::PreparedState& st, const dem::ContactParameters& c, double rate,
                       double dt, double from, double to, double every, double skin = 0.3,
                       std::int64_t* builds = nullptr) {
    dem::SimulationSettings s;
    s.skin = skin;
    dem::Simulation sim(st.particles, dem::LeesEdwardsBox(st.box_length, st.box_length, rate, dt),
                        c, s);
    sim.importHistory(st.history);
    sim.setup(false);
    const std::int64_t sample_steps = std::llround(every / (rate * dt));
    const std::int64_t last = std::llround(to / (rate * dt));
    Averages a;
    const auto t0 = Clock::now();
    for (std::int64_t k = 1; k <= last; ++k) {
        const bool sample = k % sample_steps == 0 && sim.box().strain() >= from - 1e-12;
        sim.step(sample);
        if (!sample) continue;
        const dem::Observables& o = sim.observables();
        a.shear_stress += o.total.xy;
        a.coordination += o.coordination;
        a.omega += o.mean_spin_ratio;
        a.ctau += o.torque_sign_correlation;
        ++a.samples;
    }
    a.wall_per_strain = seconds(t0) / to;
    a.shear_stress /= a.samples;
    a.coordination /= a.samples;
    a.omega /= a.samples;
    a.ctau /= a.samples;
    if (builds) *builds = sim.neighborList().buildCount();
    return a;
}

dem::PreparedState relaxed(int n, double phi, std::uint64_t seed) {
    dem::PreparationSettings s;
    s.n = n;
    s.phi = phi;
    s.seed = seed;
    return dem::prepare(s, {});
}

void timestep(bool quick) {
    std::printf("# "
                "timestep\ndt,shear_stress,coordination,omega,ctau,err_shear_stress,err_"
                "coordination,err_omega,"
                "err_ctau,wall_seconds_per_strain\n");
    const int n = quick ? 256 : 512;
    const dem::PreparedState st = relaxed(n, 0.80, 7);
    dem::ContactParameters c;
    c.attraction = 1e-3;
    const double rate = 1e-2, from = 0.05, to = quick ? 0.1 : 0.2, every = 0.0025;
    const Averages ref = shearAverages(st, c, rate, 2.5e-4, from, to, every);
    auto row = [&](double dt, const Averages& a) {
        std::printf("%.6g,%.10g,%.10g,%.10g,%.10g,%.4e,%.4e,%.4e,%.4e,%.4g\n", dt, a.shear_stress,
                    a.coordination, a.omega, a.ctau,
                    std::fabs(a.shear_stress - ref.shear_stress) / std::fabs(ref.shear_stress),
                    std::fabs(a.coordination - ref.coordination) / ref.coordination,
                    std::fabs(a.omega - ref.omega) / std::fabs(ref.omega),
                    std::fabs(a.ctau - ref.ctau), a.wall_per_strain);
    };
    row(2.5e-4, ref);
    for (double dt : {5e-4, 1e-3, 2.5e-3, 5e-3, 1e-2})
        row(dt, shearAverages(st, c, rate, dt, from, to, every));
    std::printf("# N = %d, phi = 0.80, a = 1e-3, rate %g, averages over %g <= strain <= %g; errors "
                "relative to "
                "dt = 2.5e-4 (C_tau: absolute)\n\n",
                n, rate, from, to);
}

void skin(bool quick) {
    std::printf("# skin\nshear_rate,skin,builds_per_1000_steps,ns_per_particle_step\n");
    const int n = quick ? 512 : 2048;
    const dem::PreparedState st = relaxed(n, 0.80, 9);
    dem::ContactParameters c;
    for (double rate : {1e-4, 1e-2}) {
        for (double s : {0.05, 0.1, 0.2, 0.3, 0.5, 0.8}) {
            const int steps = quick ? 500 : 2000;
            std::int64_t builds = 0;
            const Averages a = shearAverages(st, c, rate, 2.5e-3, 0.0, rate * 2.5e-3 * steps,
                                             rate * 2.5e-3 * steps, s, &builds);
            const double strain = rate * 2.5e-3 * steps;
            std::printf("%.6g,%.3g,%.4g,%.4g\n", rate, s,
                        1000.0 * static_cast<double>(builds) / steps,
                        1e9 * a.wall_per_strain * strain / (static_cast<double>(steps) * n));
        }
    }
    std::printf("\n");
}

/// Standard error of the mean of correlated samples by block averaging (10 blocks).
double standardError(const std::vector<double>& x) {
    const int blocks = 10;
    const std::size_t per = x.size() / blocks;
    if (per == 0) return NAN;
    std::vector<double> means;
    for (int b = 0; b < blocks; ++b) {
        double m = 0.0;
        for (std::size_t k = 0; k < per; ++k)
            m += x[b * per + k];
        means.push_back(m / per);
    }
    double mean = 0.0, var = 0.0;
    for (double m : means)
        mean += m / blocks;
    for (double m : means)
        var += (m - mean) * (m - mean) / (blocks - 1);
    return std::sqrt(var / blocks);
}

void size(bool quick) {
    std::printf("# size\nN,shear_stress,standard_error,relative_error,wall_seconds\n");
    dem::ContactParameters c;
    const double rate = 1e-2, from = 0.5, to = quick ? 0.8 : 2.0;
    for (int n : quick ? std::vector<int>{128, 256} : std::vector<int>{256, 1024, 4096}) {
        const dem::PreparedState st = relaxed(n, 0.80, 21);
        dem::Simulation sim(st.particles,
                            dem::LeesEdwardsBox(st.box_length, st.box_length, rate, 2.5e-3), c, {});
        sim.importHistory(st.history);
        sim.setup(false);
        std::vector<double> samples;
        const std::int64_t last = std::llround(to / (rate * 2.5e-3));
        const auto t0 = Clock::now();
        for (std::int64_t k = 1; k <= last; ++k) {
            const bool sample = k % 40 == 0 && sim.box().strain() >= from;
            sim.step(sample);
            if (sample) samples.push_back(sim.observables().total.xy);
        }
        double mean = 0.0;
        for (double v : samples)
            mean += v / samples.size();
        const double se = standardError(samples);
        std::printf("%d,%.8g,%.4g,%.4g,%.4g\n", n, mean, se, se / std::fabs(mean), seconds(t0));
    }
    std::printf("# phi = 0.80, dry, rate %g, window %g <= strain <= %g, sampled every 40 steps, 10 "
                "blocks\n\n",
                rate, from, to);
}

} // namespace

int main(int argc, char** argv) {
    const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
    const char* only = argc > 2 ? argv[2] : nullptr;
    auto want = [&](const char* s) { return !only || std::strcmp(only, s) == 0; };
    if (want("collision")) collision();
    if (want("energy")) energy(quick);
    if (want("timestep")) timestep(quick);
    if (want("skin")) skin(quick);
    if (want("size")) size(quick);
    return 0;
}
