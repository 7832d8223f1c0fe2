#include "libdem/engine/contact/force_field.hpp"

#include "libdem/engine/contact/pair_kernel.hpp"
#include "libdem/engine/neighbor/overwrite_buffer.hpp"
#include "libdem/engine/parallel/team.hpp"

#include <omp.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace dem {
namespace {

using namespace contact;

template <class Cohesion> Cohesion makeCohesion(const ContactParameters& c) {
    if constexpr (Cohesion::enabled)
        return Cohesion{c.kn, 1.0 + c.attraction, 1.0 + 2.0 * c.attraction};
    else
        return Cohesion{};
}
template <class Damping> Damping makeDamping(const ContactParameters& c) {
    if constexpr (Damping::enabled)
        return Damping{c.gamma_n};
    else
        return Damping{};
}
template <class Friction> Friction makeFriction(const ContactParameters& c, double dt) {
    if constexpr (Friction::hasHistory)
        return Friction{c.kt, c.mu, dt};
    else
        return Friction{};
}

template <class Cohesion, class Damping, class Friction, bool Sheared, bool Sample, bool Update>
void runKernel(const ForceField& ff, const simd::ParticleRecord* rec, const double* eta_n,
               Particles& p, const LeesEdwardsBox& box, NeighborList& list, ParticleVirials* sample,
               std::size_t block_begin, std::size_t block_end, double approach, bool prefetch) {
    const ContactParameters& c = ff.parameters();
    const ContactLaw<Cohesion, Damping, Friction> law{
        LinearRepulsion{c.kn}, makeCohesion<Cohesion>(c), makeDamping<Damping>(c),
        makeFriction<Friction>(c, ff.dt())};
    computeBlockForces<Cohesion, Damping, Friction, Sheared, Sample, Update>(
        law, rec, eta_n, box, list, p, sample, block_begin, block_end, approach, prefetch);
}

template <class Cohesion, class Damping, class Friction>
void fill(ForceField::Kernel (&k)[2][2][2]) {
    k[0][0][0] = &runKernel<Cohesion, Damping, Friction, false, false, false>;
    k[0][0][1] = &runKernel<Cohesion, Damping, Friction, false, false, true>;
    k[0][1][0] = &runKernel<Cohesion, Damping, Friction, false, true, false>;
    k[0][1][1] = &runKernel<Cohesion, Damping, Friction, false, true, true>;
    k[1][0][0] = &runKernel<Cohesion, Damping, Friction, true, false, false>;
    k[1][0][1] = &runKernel<Cohesion, Damping, Friction, true, false, true>;
    k[1][1][0] = &runKernel<Cohesion, Damping, Friction, true, true, false>;
    k[1][1][1] = &runKernel<Cohesion, Damping, Friction, true, true, true>;
}

template <class Cohesion, class Damping>
void selectFriction(const ContactParameters& c, ForceField::Kernel (&k)[2][2][2]) {
    if (c.hasFriction())
        fill<Cohesion, Damping, CoulombFriction>(k);
    else
        fill<Cohesion, Damping, NoFriction>(k);
}

/// `k` for systems in cache, `large` for those from ForceField::kLargeSystemPositions on.
template <class Cohesion>
void selectDamping(const ContactParameters& c, ForceField::Kernel (&k)[2][2][2],
                   ForceField::Kernel (&large)[2][2][2]) {
    if (c.hasDamping()) {
        selectFriction<Cohesion, ViscousNormalDamping>(c, k);
        selectFriction<Cohesion, ViscousNormalDampingFromMasses>(c, large);
    } else {
        selectFriction<Cohesion, NoDamping>(c, k);
        selectFriction<Cohesion, NoDamping>(c, large);
    }
}

void requireFinite(double v, const char* name) {
    if (!std::isfinite(v)) throw std::invalid_argument(std::string(name) + " must be finite");
}

} // namespace

ForceField::ForceField(const ContactParameters& c, double dt) : params_(c), dt_(dt) {
    // The engine's contract, checked for every caller; a run's parameters were checked with the
    // user's names before (RunParameters::validate).
    requireFinite(c.kn, "ContactParameters::kn");
    requireFinite(c.kt, "ContactParameters::kt");
    requireFinite(c.mu, "ContactParameters::mu");
    requireFinite(c.gamma_n, "ContactParameters::gamma_n");
    requireFinite(c.attraction, "ContactParameters::attraction");
    auto require = [](bool ok, const std::string& what) {
        if (!ok) throw std::invalid_argument("ContactParameters::" + what);
    };
    require(c.kn > 0.0, "kn = " + std::to_string(c.kn) + " must be > 0");
    require(c.kt >= 0.0, "kt = " + std::to_string(c.kt) + " must be >= 0");
    require(c.mu >= 0.0, "mu = " + std::to_string(c.mu) + " must be >= 0");
    require(c.gamma_n >= 0.0, "gamma_n = " + std::to_string(c.gamma_n) + " must be >= 0");
    require(c.attraction >= 0.0 && c.attraction <= 0.5,
            "attraction = " + std::to_string(c.attraction) + " must lie in [0, 0.5]");
    require(!(c.mu > 0.0 && c.kt == 0.0), "mu > 0 with kt = 0: Coulomb friction needs a spring");
    if (!(dt > 0.0) || !std::isfinite(dt))
        throw std::invalid_argument("dt = " + std::to_string(dt) + " must be > 0");

    if (c.hasAttraction()) {
#if DEM_ATTRACTION_KERNELS
        selectDamping<PiecewiseLinearCohesion>(c, kernels_, large_system_kernels_);
#else
        throw std::invalid_argument(
            "attraction = " + std::to_string(c.attraction) +
            ": this dem2d was built without attraction kernels (DEM_ATTRACTION_KERNELS=OFF)");
#endif
    } else
        selectDamping<NoCohesion>(c, kernels_, large_system_kernels_);
}

void gatherRecords(const Particles& p, const NeighborList& list,
                   std::vector<simd::ParticleRecord>& records) {
    const std::vector<std::uint32_t>& order = list.kernelOrder();
    records.resize(order.size());
    simd::ParticleRecord* __restrict rec = records.data();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < order.size(); ++k) {
        const std::uint32_t i = order[k];
        simd::ParticleRecord& r = rec[k];
        r.x = p.x[i];
        r.y = p.y[i];
        r.omega = p.omega[i];
        r.vy = p.vy[i];
        r.vx = p.vx[i];
        r.radius = p.radius[i];
        r.mass = p.mass[i];
        r.radius_omega = p.radius[i] * p.omega[i];
    }
}

void ForceField::prepare(const std::vector<simd::ParticleRecord>& records,
                         const NeighborList& list) {
    if (records.size() != list.kernelOrder().size())
        throw std::logic_error("ForceField: " + std::to_string(records.size()) +
                               " records for a list of " +
                               std::to_string(list.kernelOrder().size()) + " kernel positions");
    if (!params_.hasDamping() || largeSystem(list) || eta_n_build_ == list.buildCount()) return;
    // Per list entry, once per build: the kernel then divides only where it must.
    const simd::ParticleRecord* rec = records.data();
    resizeForOverwrite(eta_n_, list.tableSize()); // every entry is written below
    const std::uint32_t* nbr = list.slotNeighbors();
    const double gamma_n = params_.gamma_n;
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < list.blockCount(); ++b)
        for (std::uint32_t s = 0; s < list.blockSlots(b); ++s)
            for (int l = 0; l < simd::kLanes; ++l) {
                const std::size_t e = list.blockStart(b) + s * simd::kLanes + l;
                eta_n_[e] = ViscousNormalDamping::etaN(rec[b * simd::kLanes + l].mass,
                                                       rec[nbr[e]].mass, gamma_n);
            }
    eta_n_build_ = list.buildCount();
}

void ForceField::computeBlocks(const std::vector<simd::ParticleRecord>& records, Particles& p,
                               const LeesEdwardsBox& box, NeighborList& list,
                               ParticleVirials* sample, bool update_history,
                               std::size_t block_begin, std::size_t block_end,
                               double approach) const {
    // A box that has never been sheared (offset and rate zero) needs no image terms.
    const bool sheared = box.offset() != 0.0 || box.shearRate() != 0.0;
    const bool large = largeSystem(list);
    (large ? large_system_kernels_
           : kernels_)[sheared ? 1 : 0][sample ? 1 : 0][update_history ? 1 : 0](
        *this, records.data(), eta_n_.data(), p, box, list, sample, block_begin, block_end,
        approach, large);
}

void ForceField::compute(const std::vector<simd::ParticleRecord>& records, Particles& p,
                         const LeesEdwardsBox& box, NeighborList& list, ParticleVirials* sample,
                         bool update_history) {
    prepare(records, list);
    if (sample) sample->beginSample(p.size(), list.tableSize());
    const double approach = list.approach();
#pragma omp parallel
    {
        const parallel::Range mine =
            parallel::staticRange(list.blockCount(), omp_get_thread_num(), omp_get_num_threads());
        computeBlocks(records, p, box, list, sample, update_history, mine.begin, mine.end,
                      approach);
    }
}

std::string ForceField::kernelName() const {
    std::ostringstream s;
    s << "repulsion";
    if (params_.hasAttraction()) s << "+attraction";
    if (params_.hasDamping()) s << "+damping";
    if (params_.hasFriction()) s << "+friction";
    return s.str();
}

} // namespace dem
