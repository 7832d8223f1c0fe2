#include "libdem/sim/simulation.hpp"

#include "libdem/integrate/velocity_verlet.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dem {
namespace {

Particles validated(Particles p) {
    if (p.size() < 2)
        throw std::invalid_argument("N = " + std::to_string(p.size()) +
                                    ": need at least 2 particles");
    for (std::size_t i = 0; i < p.size(); ++i) {
        const std::string who = "particle id " + std::to_string(p.id[i]);
        if (!(p.radius[i] > 0.0) || !std::isfinite(p.radius[i]))
            throw std::invalid_argument(who + ": diameter must be positive and finite");
        if (!(p.mass[i] > 0.0) || !std::isfinite(p.mass[i]))
            throw std::invalid_argument(who + ": mass must be positive and finite");
        for (double v : {p.x[i], p.y[i], p.vx[i], p.vy[i], p.omega[i]})
            if (!std::isfinite(v))
                throw std::invalid_argument(who + ": non-finite position or velocity");
        if (i > 0 && p.id[i] <= p.id[i - 1])
            throw std::invalid_argument(who + ": ids must be unique and stored in ascending order");
    }
    return p;
}

} // namespace

double maxRadius(const Particles& p) {
    return p.radius.empty() ? 0.0 : *std::max_element(p.radius.begin(), p.radius.end());
}

Simulation::Simulation(Particles particles, LeesEdwardsBox box, const ContactParameters& contact,
                       const SimulationSettings& settings)
    : particles_(validated(std::move(particles))), box_(box), force_field_(contact, box.dt()),
      settings_(settings),
      list_(force_field_.interactionRange(maxRadius(particles_)), settings.skin,
            force_field_.needsHistory(), force_field_.parameters().rangeFactor()) {
    list_.setSkipUnreachableSlots(settings.skip_unreachable_slots);
    profile_.bins =
        settings.profile_bins > 0 ? settings.profile_bins : defaultProfileBins(box_.ly());
    wrapIntoBox();
    list_.build(particles_, box_);
    kick_factors_ = kickFactors(particles_, box_.dt());
}

void Simulation::importHistory(const std::vector<ContactRecord>& records) {
    dem::importHistory(list_, particles_, records);
}

std::vector<ContactRecord> Simulation::exportHistory() const {
    return dem::exportHistory(list_, particles_);
}

void Simulation::wrapIntoBox() {
    Particles& p = particles_;
    const bool have_reference = list_.buildCount() > 0;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.x[i] >= box_.xlo() && p.x[i] < box_.xlo() + box_.lx() && p.y[i] >= box_.ylo() &&
            p.y[i] < box_.ylo() + box_.ly())
            continue;
        const LeesEdwardsBox::Shift s = box_.wrap(p.x[i], p.y[i], p.vx[i]);
        if (have_reference) list_.shiftReference(i, s.dx, s.dy);
    }
}

void Simulation::evaluate(bool sample, bool update_history) {
    force_field_.compute(particles_, box_, list_, sample ? &virials_ : nullptr, update_history);
    if (settings_.drag > 0.0) {
        Particles& p = particles_;
        for (std::size_t i = 0; i < p.size(); ++i) {
            p.fx[i] -= settings_.drag * p.vx[i];
            p.fy[i] -= settings_.drag * p.vy[i];
        }
    }
}

void Simulation::setup(bool sample) {
    if (list_.needsRebuild(particles_, box_)) list_.build(particles_, box_);
    evaluate(sample, false);
    if (sample) observables_ = measure(particles_, box_, list_, virials_, profile_);
}

void Simulation::step(bool sample) {
    box_.setStep(box_.step() + 1);
    const DriftOutcome drift =
        kickDriftWrap(particles_, kick_factors_, box_, list_.referenceX(), list_.referenceY());
    if (!drift.finite) checkFinite();
    if (list_.advance(drift.max_displacement_sq, box_)) list_.build(particles_, box_);
    evaluate(sample, true);
    kick(particles_, kick_factors_);
    if (sample) {
        observables_ = measure(particles_, box_, list_, virials_, profile_);
        checkOverlap();
    }
}

void Simulation::checkFinite() const {
    const Particles& p = particles_;
    bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite)
    for (std::size_t i = 0; i < p.size(); ++i)
        finite = finite && std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i]);
    if (finite) return;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i])) continue;
        std::ostringstream m;
        m.precision(6);
        m << "step " << box_.step() << ": particle id " << p.id[i]
          << " has a non-finite state (x = " << p.x[i] << ", y = " << p.y[i] << ", vx = " << p.vx[i]
          << ", vy = " << p.vy[i] << ", omega = " << p.omega[i] << ", fx = " << p.fx[i]
          << ", fy = " << p.fy[i] << ")";
        throw NumericalFailure(m.str());
    }
}

void Simulation::checkOverlap() const {
    const double limit = settings_.max_overlap_fraction;
    if (limit <= 0.0 || observables_.max_overlap_fraction <= limit) return;
    std::ostringstream m;
    m.precision(4);
    m << "step " << box_.step() << ": particles id " << observables_.max_overlap_id_i << " and "
      << observables_.max_overlap_id_j << " overlap by " << observables_.max_overlap_fraction
      << " of their contact distance (guard: " << limit
      << "; dt too large, or kn too soft for the load?)";
    throw NumericalFailure(m.str());
}

double Simulation::kineticEnergyPerParticle() const {
    const Particles& p = particles_;
    double ke = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        ke += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    return ke / static_cast<double>(p.size());
}

} // namespace dem
