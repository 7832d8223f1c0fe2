#include "libdem/engine/sim/simulation.hpp"

#include "libdem/engine/integrate/velocity_verlet.hpp"
#include "libdem/engine/parallel/team.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dem {
namespace {

/// While it lives, OpenMP regions run with at most one thread per block of simd::kLanes particles
/// (and so the team runs too). A thread without a block has nothing to do but wait, and such
/// threads made the list rebuild at other steps than with fewer threads: the results were no
/// longer the same bits on any thread count (seen with 5 threads on 64 disks).
class ThreadsAtMost {
public:
    explicit ThreadsAtMost(std::size_t particles) {
        const int blocks = static_cast<int>(
            std::max<std::size_t>(1, (particles + simd::kLanes - 1) / simd::kLanes));
        const int now = omp_get_max_threads();
        if (now > blocks) {
            restore_ = now;
            omp_set_num_threads(blocks);
        }
    }
    ~ThreadsAtMost() {
        if (restore_ > 0) omp_set_num_threads(restore_);
    }
    ThreadsAtMost(const ThreadsAtMost&) = delete;
    ThreadsAtMost& operator=(const ThreadsAtMost&) = delete;

private:
    int restore_ = 0;
};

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

namespace {

/// The dynamic state a kernel record carries, into particle i.
void takeDynamicState(const simd::ParticleRecord& r, Particles& p, std::size_t i) {
    p.x[i] = r.x;
    p.y[i] = r.y;
    p.vx[i] = r.vx;
    p.vy[i] = r.vy;
    p.omega[i] = r.omega;
}

/// dst[m] = src[index[m]].
void gather(const Particles& src, const std::vector<std::uint32_t>& index, Particles& dst) {
    dst.resize(index.size());
#pragma omp parallel for schedule(static)
    for (std::size_t m = 0; m < index.size(); ++m)
        copyParticle(src, index[m], dst, m);
}

/// v[m] becomes v[old_of[m]], through `scratch` (both keep their capacity).
void permute(std::vector<double>& v, const std::vector<std::uint32_t>& old_of,
             std::vector<double>& scratch) {
    scratch.resize(v.size());
#pragma omp parallel for schedule(static)
    for (std::size_t m = 0; m < old_of.size(); ++m)
        scratch[m] = v[old_of[m]];
    v.swap(scratch);
}

/// dst[index[m]] = src[m] (the inverse of gather).
void scatter(const Particles& src, const std::vector<std::uint32_t>& index, Particles& dst) {
    for (std::size_t m = 0; m < index.size(); ++m)
        copyParticle(src, m, dst, index[m]);
}

} // namespace

Simulation::Simulation(Particles particles, LeesEdwardsBox box, const ContactParameters& contact,
                       const SimulationSettings& settings)
    : particles_(validated(std::move(particles))), box_(box), force_field_(contact, box.dt()),
      settings_(settings),
      list_(force_field_.interactionRange(maxRadius(particles_)), settings.skin,
            force_field_.needsHistory(), force_field_.parameters().rangeFactor()) {
    const ThreadsAtMost threads(particles_.size());
    list_.setSkipUnreachableSlots(settings.skip_unreachable_slots);
    skin_policy_.largest = settings.skin;
    skin_policy_.adaptive = particles_.size() >= settings.adaptive_skin_from;
    skin_policy_.target_lifetime = settings.skin_target_lifetime;
    force_field_.setLargeSystemFrom(settings.large_system_from);
    profile_.bins =
        settings.profile_bins > 0 ? settings.profile_bins : defaultProfileBins(box_.ly());
    wrapIntoBox();
    by_id_.resize(particles_.size());
    for (std::size_t m = 0; m < by_id_.size(); ++m)
        by_id_[m] = static_cast<std::uint32_t>(m);
    kick_factors_ = kickFactors(particles_, box_.dt());
    // Room for a team's halos beyond the kernel positions (RecordHalo), reserved before the
    // first gather: growing the array later would move every record in the middle of a run, and
    // untouched room costs no memory.
    records_.reserve(particles_.size() + simd::kLanes + particles_.size() / 8 + 4096);
    rebuildList();
}

void Simulation::rebuildList() {
    syncParticles();
    // Each list but the first takes its skin from how long the last one lived.
    const double skin = list_.buildCount() == 0
                            ? skin_policy_.first()
                            : skin_policy_.next(list_.skin(), box_.step() - list_.buildStep());
    list_.build(particles_, box_, skin);
    adoptKernelOrder();
}

void Simulation::adoptKernelOrder() {
    const std::vector<std::uint32_t> old_of = list_.renumberToKernelOrder();
    bool identity = true;
    for (std::size_t k = 0; k < old_of.size() && identity; ++k)
        identity = old_of[k] == k;
    if (!identity) {
        // Through buffers kept for their capacity: a build allocates nothing once warm.
        gather(particles_, old_of, renumbered_);
        std::swap(particles_, renumbered_);
        permute(kick_factors_.velocity, old_of, renumbered_doubles_);
        permute(kick_factors_.spin, old_of, renumbered_doubles_);
        std::vector<std::uint32_t>& new_of = renumbered_indices_;
        new_of.resize(old_of.size());
#pragma omp parallel for schedule(static)
        for (std::size_t m = 0; m < old_of.size(); ++m)
            new_of[old_of[m]] = static_cast<std::uint32_t>(m);
#pragma omp parallel for schedule(static)
        for (std::size_t m = 0; m < by_id_.size(); ++m)
            by_id_[m] = new_of[by_id_[m]];
        virials_.renumber(old_of);
    }
    gatherRecords(particles_, list_, records_);
}

void Simulation::syncParticles() {
    if (soa_current_) return;
    Particles& p = particles_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < p.size(); ++i)
        takeDynamicState(records_[i], p, i);
    soa_current_ = true;
}

const Particles& Simulation::particles() const {
    if (by_id_view_stale_ && !by_id_view_changed_) {
        gather(particles_, by_id_, by_id_view_);
        Particles& v = by_id_view_;
        if (!soa_current_) // the records hold the dynamic state
            for (std::size_t m = 0; m < by_id_.size(); ++m)
                takeDynamicState(records_[by_id_[m]], v, m);
        if (half_kick_pending_) { // the owed half-kick, as kick() would apply it
            for (std::size_t m = 0; m < by_id_.size(); ++m) {
                const std::uint32_t i = by_id_[m];
                v.vx[m] += kick_factors_.velocity[i] * v.fx[m];
                v.vy[m] += kick_factors_.velocity[i] * v.fy[m];
                v.omega[m] += kick_factors_.spin[i] * v.torque[m];
            }
        }
        by_id_view_stale_ = false;
    }
    return by_id_view_;
}

Particles& Simulation::particles() {
    static_cast<const Simulation&>(*this).particles();
    by_id_view_changed_ = true;
    return by_id_view_;
}

void Simulation::absorbChanges() {
    if (!by_id_view_changed_) return;
    scatter(by_id_view_, by_id_, particles_);
    soa_current_ = true;
    half_kick_pending_ = false; // the view held the kicked velocities
    kick_factors_ = kickFactors(particles_, box_.dt());
    gatherRecords(particles_, list_, records_);
    by_id_view_changed_ = false;
    by_id_view_stale_ = false;
}

std::vector<double> Simulation::particlePressure() const {
    const std::vector<double> internal = dem::particlePressure(particles_, virials_);
    std::vector<double> out(internal.size());
    for (std::size_t m = 0; m < out.size(); ++m)
        out[m] = internal[by_id_[m]];
    return out;
}

void Simulation::restoreNeighborList(const NeighborList::BuildRecord& record) {
    const ThreadsAtMost threads(particles_.size());
    absorbChanges();
    syncParticles();
    NeighborList::BuildRecord internal = record;
    for (std::size_t m = 0; m < by_id_.size() && m < record.x.size(); ++m) {
        const std::size_t k = by_id_[m];
        internal.x[k] = record.x[m];
        internal.y[k] = record.y[m];
        internal.ref_x[k] = record.ref_x[m];
        internal.ref_y[k] = record.ref_y[m];
        if (!record.sheared_ref_x.empty()) internal.sheared_ref_x[k] = record.sheared_ref_x[m];
    }
    list_.restore(particles_, box_, internal);
    adoptKernelOrder();
}

NeighborList::BuildRecord Simulation::neighborListRecord() const {
    NeighborList::BuildRecord internal = list_.buildRecord();
    NeighborList::BuildRecord out = internal;
    for (std::size_t m = 0; m < by_id_.size(); ++m) {
        const std::size_t k = by_id_[m];
        out.x[m] = internal.x[k];
        out.y[m] = internal.y[k];
        out.ref_x[m] = internal.ref_x[k];
        out.ref_y[m] = internal.ref_y[k];
        out.sheared_ref_x[m] = internal.sheared_ref_x[k];
    }
    return out;
}

void Simulation::importHistory(const std::vector<ContactRecord>& records) {
    const ThreadsAtMost threads(particles_.size());
    absorbChanges();
    dem::importHistory(list_, particles_, records);
}

std::vector<ContactRecord> Simulation::exportHistory() const {
    return dem::exportHistory(list_, particles_); // ids only: any storage order
}

void Simulation::wrapIntoBox() {
    Particles& p = particles_;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.x[i] >= box_.xlo() && p.x[i] < box_.xlo() + box_.lx() && p.y[i] >= box_.ylo() &&
            p.y[i] < box_.ylo() + box_.ly())
            continue;
        box_.wrap(p.x[i], p.y[i], p.vx[i]);
    }
}

void Simulation::evaluate(bool sample, bool update_history) {
    force_field_.compute(records_, particles_, box_, list_, sample ? &virials_ : nullptr,
                         update_history);
    if (settings_.drag > 0.0) {
        Particles& p = particles_;
        for (std::size_t i = 0; i < p.size(); ++i) { // the velocities the kernel saw
            p.fx[i] -= settings_.drag * records_[i].vx;
            p.fy[i] -= settings_.drag * records_[i].vy;
        }
    }
}

void Simulation::setup(bool sample) {
    const ThreadsAtMost threads(particles_.size());
    absorbChanges();
    syncParticles();
    if (half_kick_pending_) {
        kick(particles_, kick_factors_);
        half_kick_pending_ = false;
    }
    if (list_.needsRebuild(particles_, box_))
        rebuildList();
    else
        gatherRecords(particles_, list_, records_);
    evaluate(sample, false);
    stateChanged();
    if (sample) {
        observables_ = measure(particles_, box_, list_, virials_, profile_, by_id_.data());
        takePairs();
    }
}

void Simulation::recordPairs(bool on) {
    virials_.recordEntryForces(on);
}

void Simulation::takePairs() {
    if (virials_.recordsEntryForces())
        pairs_ = sampledPairs(particles_, list_, virials_);
    else
        pairs_.reset();
}

void Simulation::step(bool sample) {
    const ThreadsAtMost threads(particles_.size());
    absorbChanges();
    stateChanged();
    box_.setStep(box_.step() + 1);
    const DriftOutcome drift =
        kickDriftWrap(records_.data(), particles_, kick_factors_, box_, list_.references(),
                      list_.reachReferences(), half_kick_pending_);
    half_kick_pending_ = false;
    soa_current_ = false;
    finishStep(drift, sample);
}

void Simulation::finishStep(const DriftOutcome& drift, bool sample) {
    if (!drift.finite) {
        syncParticles();
        checkFinite();
    }
    if (list_.advance(drift.spread, drift.reach_spread, box_)) rebuildList();
    evaluate(sample, true);
    if (sample) {
        syncParticles();
        kick(particles_, kick_factors_);
        gatherRecords(particles_, list_, records_); // the kicked velocities
        observables_ = measure(particles_, box_, list_, virials_, profile_, by_id_.data());
        takePairs();
        checkOverlap();
    } else {
        half_kick_pending_ = true;
    }
}

void Simulation::advance(std::int64_t steps) {
    const ThreadsAtMost threads(particles_.size());
    while (steps > 0) {
        absorbChanges();
        stateChanged();
        const TeamSteps run = runTeamSteps(steps);
        steps -= run.completed;
        if (run.interrupted) {
            finishStep(run.drift, false);
            --steps;
        }
    }
}

Simulation::TeamSteps Simulation::runTeamSteps(std::int64_t steps) {
    force_field_.prepare(records_, list_);
    struct alignas(64) PerThread { // a line of its own: written by one thread, read by all
        DriftOutcome drift[2];     ///< by the parity of the step (see RecordHalo)
        double busy_seconds = 0.0; ///< drift and kernel since the last balance
    };
    const int capacity = std::max(1, omp_get_max_threads()); // at most the blocks (ThreadsAtMost)
    const int cpus = parallel::usableCpus();
    std::vector<PerThread> shared(static_cast<std::size_t>(capacity));
    parallel::TeamBarrier barrier(capacity);
    const std::size_t n = particles_.size();
    const std::size_t positions = records_.size(); // kernel positions: n and the padding
    const std::size_t blocks = list_.blockCount();
    const double drag = settings_.drag;
    if (halo_.capacity() < capacity) halo_ = parallel::RecordHalo(capacity);
    // The balance counts its steps and the threads' busy times across runs: at large N a run
    // between two looks of the shear loop can be shorter than kBalanceSteps.
    if (balance_.busy.size() != static_cast<std::size_t>(capacity)) {
        balance_.busy.assign(static_cast<std::size_t>(capacity), 0.0);
        balance_.steps = 0;
        balance_.imbalance = {};
    }
    TeamSteps run;
    double team_approach = list_.approach(), team_reach_strain = list_.reachStrain();
    LeesEdwardsBox team_box = box_;
    std::vector<double> team_shares;
#pragma omp parallel num_threads(capacity)
    {
        const int t = omp_get_thread_num();
        const int team = omp_get_num_threads();
#pragma omp single
        barrier.setSize(team, team <= cpus);
        // Each thread owns a contiguous share of the blocks and their particles: it drifts them
        // and sums their forces, and what its blocks read of the others' particles comes through
        // its halo. The shares follow the threads' measured speeds (see balance below); a new
        // split ends the run, and the next starts from it.
        parallel::ThreadShares shares(team, fixedOrLearnedShares(team));
        std::vector<parallel::Range> ranges(static_cast<std::size_t>(team));
        for (int u = 0; u < team; ++u)
            ranges[static_cast<std::size_t>(u)] =
                parallel::particlesOfBlocks(shares.items(blocks, u), positions, simd::kLanes);
        const parallel::Range my_blocks = shares.items(blocks, t);
        const parallel::Range mine = parallel::particlesOfBlocks(my_blocks, n, simd::kLanes);
        if (team > 1) halo_.listImports(t, list_, my_blocks, ranges);
        barrier.arriveAndWait(t);
#pragma omp single
        records_.resize(team > 1 ? halo_.place(team, positions) : positions); // one: no halo
        // The single's end waits for all: records_ has its final size.
        if (team > 1) halo_.redirect(t, list_);
        simd::ParticleRecord* records = records_.data();
        LeesEdwardsBox box = box_;          // every thread advances its own copy alike
        double approach = list_.approach(); // the reach bound since the last reach refresh
        const DisplacementReferences references = list_.references();      // each its own range
        DisplacementReferences reach_references = list_.reachReferences(); // likewise
        std::int64_t since_refresh = 0;
        bool pending_half_kick = half_kick_pending_;
        std::int64_t done = 0;
        bool interrupted = false;
        DriftOutcome all;
        PerThread& own = shared[static_cast<std::size_t>(t)];
        own.busy_seconds = balance_.busy[static_cast<std::size_t>(t)];
        std::int64_t since_balance = balance_.steps;
        parallel::SustainedImbalance imbalance = balance_.imbalance; // each its identical copy
        std::vector<double> busy(static_cast<std::size_t>(team));    // the team's, at a balance
        for (; done < steps; ++done) {
            const unsigned parity = static_cast<unsigned>(done & 1);
            const auto drift_start = std::chrono::steady_clock::now();
            box.setStep(box.step() + 1);
            own.drift[parity] =
                driftRange(records, particles_, kick_factors_, box, references, reach_references,
                           pending_half_kick, mine.begin, mine.end);
            pending_half_kick = true;
            if (team > 1) halo_.pack(t, records, team, parity);
            const auto drift_end = std::chrono::steady_clock::now();
            // Every record has moved and is packed. The only barrier of a step: a thread past it
            // may pack the next step into the other buffer while another still unpacks this one,
            // and nothing else is shared (forces, springs and records are per thread).
            barrier.arriveAndWait(t);
            all = DriftOutcome{};
            for (int u = 0; u < team; ++u)
                all = all.merged(shared[static_cast<std::size_t>(u)].drift[parity]);
            // The same decision on every thread: they leave the loop together.
            if (!all.finite || list_.needsRebuildAfter(all.spread, box)) {
                interrupted = true;
                break;
            }
            approach = std::max(approach, list_.reachBound(all.reach_spread, box,
                                                           reach_references.reference_strain));
            const auto kernel_start = std::chrono::steady_clock::now();
            if (team > 1) halo_.unpack(t, records, parity);
            force_field_.computeBlocks(records_, particles_, box, list_, nullptr, true,
                                       my_blocks.begin, my_blocks.end, approach);
            // The slots each block reads grow with the approach since the gaps were measured:
            // measure them again now and then (the same decision on every thread, each for its
            // own blocks; which slots are read changes no bit).
            if (++since_refresh >= kReachRefreshMinSteps && approach >= kReachRefreshApproach) {
                list_.refreshReach(records, box, my_blocks.begin, my_blocks.end, approach);
                reach_references.reference_strain = box.strain();
                approach = 0.0;
                since_refresh = 0;
            }
            if (drag > 0.0)
                for (std::size_t i = mine.begin; i < mine.end; ++i) {
                    particles_.fx[i] -= drag * records[i].vx; // as evaluate()
                    particles_.fy[i] -= drag * records[i].vy;
                }
            own.busy_seconds +=
                std::chrono::duration<double>(drift_end - drift_start).count() +
                std::chrono::duration<double>(std::chrono::steady_clock::now() - kernel_start)
                    .count();
            // Balance: every kBalanceSteps, all threads read the same busy times and compute the
            // same new shares, once two windows in a row found the same imbalance. Which thread
            // sums a particle's forces changes no bit.
            if (team > 1 && settings_.thread_shares.empty() && ++since_balance >= kBalanceSteps) {
                since_balance = 0;
                barrier.arriveAndWait(t); // all are done with this step
                for (int u = 0; u < team; ++u)
                    busy[static_cast<std::size_t>(u)] =
                        shared[static_cast<std::size_t>(u)].busy_seconds;
                barrier.arriveAndWait(t); // all have read before anyone restarts its clock
                own.busy_seconds = 0.0;
                const std::vector<double> lasting = imbalance.confirm(busy);
                if (!lasting.empty() && shares.rebalance(lasting, blocks)) {
                    ++done;
                    break;
                }
            }
        }
        if (team > 1) halo_.restore(t, list_);
        balance_.busy[static_cast<std::size_t>(t)] = own.busy_seconds; // its own entry
        if (t == 0) {
            balance_.steps = since_balance;
            balance_.imbalance = imbalance;
            team_box = box;
            team_approach = approach;
            team_reach_strain = reach_references.reference_strain;
            run.completed = done;
            run.interrupted = interrupted;
            run.drift = all;
            team_shares = shares.fractions();
        }
    }
    records_.resize(positions);
    box_ = team_box;
    list_.recordReach(team_approach, team_reach_strain);
    learned_shares_ = team_shares;
    if (run.completed > 0 || run.interrupted) {
        soa_current_ = false;
        // The interrupted step's drift took the owed half-kick; finishStep() owes the next.
        half_kick_pending_ = !run.interrupted;
    }
    return run;
}

std::vector<double> Simulation::fixedOrLearnedShares(int team) const {
    if (settings_.thread_shares.size() == static_cast<std::size_t>(team))
        return settings_.thread_shares;
    if (learned_shares_.size() == static_cast<std::size_t>(team)) return learned_shares_;
    return {};
}

void Simulation::checkFinite() const {
    const Particles& p = particles_;
    bool finite = true;
#pragma omp parallel for schedule(static) reduction(&& : finite)
    for (std::size_t i = 0; i < p.size(); ++i)
        finite = finite && std::isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i]);
    if (finite) return;
    for (const std::uint32_t i : by_id_) { // the first by id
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
    const Particles& p = particles(); // id order: the bits do not depend on the storage
    double ke = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i)
        ke += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    return ke / static_cast<double>(p.size());
}

} // namespace dem
