#include "libdem/protocol/preparation.hpp"

#include "libdem/engine/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

namespace dem {

namespace {

/// Uniform double in [0, 1) from the top 53 bits: the same numbers on every platform.
double uniform01(std::mt19937_64& rng) {
    return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

/// Ids are labels the preparation is free to choose: number the relaxed disks 1..N along a
/// boustrophedon path through cells about 2 d0 wide, so that storage order (ascending id) is
/// spatial order and neighbours sit close in memory (as LAMMPS's atom sorting does). Springs are
/// relabelled with their pairs.
void numberAlongSnake(PreparedState& st, double box_length) {
    Particles& p = st.particles;
    const std::size_t n = p.size();
    const int cells = std::max(1, static_cast<int>(box_length / 2.0));
    const double width = box_length / cells;
    std::vector<std::int64_t> key(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int cx = std::clamp(static_cast<int>(p.x[i] / width), 0, cells - 1);
        const int cy = std::clamp(static_cast<int>(p.y[i] / width), 0, cells - 1);
        key[i] = static_cast<std::int64_t>(cy) * cells + (cy % 2 == 0 ? cx : cells - 1 - cx);
    }
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    Particles sorted;
    sorted.resize(n);
    std::vector<std::int64_t> new_id(n); // by old index (old ids are 1..N in index order)
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = order[k];
        new_id[i] = static_cast<std::int64_t>(k) + 1;
        sorted.id[k] = new_id[i];
        sorted.type[k] = p.type[i];
        sorted.radius[k] = p.radius[i];
        sorted.mass[k] = p.mass[i];
        sorted.x[k] = p.x[i];
        sorted.y[k] = p.y[i];
    }
    p = std::move(sorted);
    for (ContactRecord& r : st.history) {
        std::int64_t a = new_id[static_cast<std::size_t>(r.id_i - 1)],
                     b = new_id[static_cast<std::size_t>(r.id_j - 1)];
        if (a > b) {
            // The record holds the (i, j) spring; the (j, i) one is its exact negation.
            std::swap(a, b);
            r.sx = -r.sx;
            r.sy = -r.sy;
        }
        r.id_i = a;
        r.id_j = b;
    }
    std::sort(st.history.begin(), st.history.end(),
              [](const ContactRecord& a, const ContactRecord& b) {
                  return a.id_i != b.id_i ? a.id_i < b.id_i : a.id_j < b.id_j;
              });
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

namespace {

void checkSettings(const PreparationSettings& s) {
    if (!(s.phi > 0.0 && s.phi < 1.0))
        throw std::invalid_argument("phi = " + std::to_string(s.phi) + ": must lie in (0, 1)");
    if (s.n < 2) throw std::invalid_argument("N = " + std::to_string(s.n) + ": must be at least 2");
}

/// The relaxation's engine: the purely repulsive law (attraction off) with the viscous drag.
std::unique_ptr<Simulation> relaxingSimulation(const PreparationSettings& s,
                                               const ContactParameters& contact,
                                               Particles particles, const LeesEdwardsBox& box) {
    ContactParameters repulsive = contact;
    repulsive.attraction = 0.0;
    SimulationSettings settings;
    settings.skin = s.skin;
    settings.drag = s.drag;
    return std::make_unique<Simulation>(std::move(particles), box, repulsive, settings);
}

} // namespace

Relaxation::Relaxation(const PreparationSettings& s, const ContactParameters& contact)
    : settings_(s) {
    checkSettings(s);
    box_length_ = boxLengthFor(s.n, s.phi, s.diameter_ratio);
    sim_ = relaxingSimulation(s, contact, placeRandomly(s.n, box_length_, s.diameter_ratio, s.seed),
                              LeesEdwardsBox(box_length_, box_length_, 0.0, s.dt));
    sim_->setup(false);
    ke_ = sim_->kineticEnergyPerParticle();
}

Relaxation::Relaxation(const PreparationSettings& s, const ContactParameters& contact,
                       const Particles& particles, const LeesEdwardsBox& box,
                       const std::vector<ContactRecord>& springs, const NeighborListRecord* list,
                       std::int64_t step)
    : settings_(s), step_(step) {
    checkSettings(s);
    box_length_ = boxLengthFor(s.n, s.phi, s.diameter_ratio);
    if (particles.size() != static_cast<std::size_t>(s.n) || box.lx() != box_length_)
        throw std::invalid_argument("the relaxation checkpoint is not of this placement (N = " +
                                    std::to_string(s.n) + ", phi)");
    sim_ = relaxingSimulation(s, contact, particles, box);
    if (list) sim_->restoreNeighborList(*list);
    if (sim_->forceField().needsHistory()) sim_->importHistory(springs);
    ke_ = sim_->kineticEnergyPerParticle();
}

bool Relaxation::run(const std::function<bool()>& stop,
                     const std::function<void(std::int64_t, double)>& progress) {
    // Placement starts at rest, where the kinetic energy is small but the forces are not balanced:
    // the system is relaxed once the kinetic energy is below the threshold *and falling* (or
    // exactly zero: no force acts at all).
    while (!relaxed_ && step_ < settings_.max_steps) {
        const double previous = ke_;
        sim_->step(false);
        ++step_;
        ke_ = sim_->kineticEnergyPerParticle();
        if (!std::isfinite(ke_))
            throw std::runtime_error(
                "preparation: kinetic energy became non-finite at relaxation step " +
                std::to_string(step_));
        relaxed_ = ke_ < settings_.ke_threshold && (ke_ < previous || ke_ == 0.0);
        if (progress && step_ % 1000 == 0) progress(step_, ke_);
        if (!relaxed_ && stop && stop()) return false;
    }
    if (!relaxed_) {
        std::ostringstream m;
        m << "preparation: kinetic energy per particle " << ke_ << " still above "
          << settings_.ke_threshold << " after relax-max-steps = " << settings_.max_steps;
        throw std::runtime_error(m.str());
    }
    return true;
}

PreparedState Relaxation::finish() const {
    if (!relaxed_) throw std::logic_error("Relaxation::finish before the system relaxed");
    PreparedState out;
    out.box_length = box_length_;
    out.relaxation_steps = step_;
    out.kinetic_energy_per_particle = ke_;
    out.history = sim_->exportHistory();
    out.particles = sim_->particles();
    Particles& p = out.particles;
    std::fill(p.vx.begin(), p.vx.end(), 0.0);
    std::fill(p.vy.begin(), p.vy.end(), 0.0);
    std::fill(p.omega.begin(), p.omega.end(), 0.0);
    std::fill(p.fx.begin(), p.fx.end(), 0.0);
    std::fill(p.fy.begin(), p.fy.end(), 0.0);
    std::fill(p.torque.begin(), p.torque.end(), 0.0);
    numberAlongSnake(out, out.box_length);
    return out;
}

PreparedState prepare(const PreparationSettings& s, const ContactParameters& contact,
                      const std::function<void(std::int64_t, double)>& progress) {
    Relaxation relaxation(s, contact);
    relaxation.run({}, progress);
    return relaxation.finish();
}

} // namespace dem
