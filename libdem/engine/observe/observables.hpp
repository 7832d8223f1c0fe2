#pragma once
// Sampled observables of the paper (section "Results"): stress (eq. stress) and its decomposition,
// pressure, coordination z, tau_rms, Omega (eq. omega), C_tau (eq. ctau), energies, and the
// per-particle conservative pressure p_i^(c). Sign convention: sigma = -(1/A)[kinetic + virial],
// so compression gives p = -(sigma_xx + sigma_yy)/2 > 0 and shear flow along +x with gradient +y
// gives sigma_xy > 0 (LAMMPS pxy = -sigma_xy). Units: kn/d0 (2D stress = force per length).
#include "libdem/core/lees_edwards_box.hpp"
#include "libdem/engine/neighbor/neighbor_list.hpp"
#include "libdem/engine/observe/virial_sample.hpp"
#include "libdem/core/particles.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace dem {

struct StressTensor {
    double xx = 0.0, yy = 0.0, xy = 0.0, yx = 0.0;
    double pressure() const { return -0.5 * (xx + yy); }
};

struct Observables {
    double strain = 0.0;
    std::array<StressTensor, kVirialPartCount>
        part{}; ///< repulsive, attractive, dissipative, tangential
    StressTensor kinetic{};
    StressTensor total{};                 ///< sum of the five parts
    double coordination = 0.0;            ///< z = 2 N_contacts / N
    double torque_rms = 0.0;              ///< <tau_i^2>^(1/2)
    double mean_spin_ratio = 0.0;         ///< Omega = <omega_i> / (-rate/2); NaN without shear
    double torque_sign_correlation = 0.0; ///< C_tau over contacts, sgn(0) = 0; NaN without contacts
    double kinetic_energy = 0.0;          ///< sum m v^2 / 2, lab frame
    double fluctuating_kinetic_energy = 0.0; ///< sum m dv^2 / 2, relative to V_x(y)
    double rotational_energy = 0.0;          ///< sum I omega^2 / 2
    double max_overlap = 0.0;                ///< max (d_ij - r_ij) over contacts [d0]
    double max_overlap_fraction = 0.0; ///< max (d_ij - r_ij) / d_ij over contacts (not stored)
    std::int64_t max_overlap_id_i = -1, max_overlap_id_j = -1; ///< the pair of the largest fraction
};

/// Settings of the local mean-flow profile V_x(y) used by the kinetic stress.
struct FlowProfile {
    int bins = 1; ///< equal-width bins along y; V_x is the mass-weighted mean vx of each bin
};

/// Number of profile bins a run uses by default: bins about 2 d0 wide.
int defaultProfileBins(double ly);

/// Everything above from the state after the final half-kick of a sample step and the virials the
/// pair loop stored at that step.
/// `visit`: the order in which per-particle terms are summed (storage indices; null: storage
/// order), so that the sums' bits do not depend on how the particles are stored.
Observables measure(const Particles& p, const LeesEdwardsBox& box, const NeighborList& list,
                    const ParticleVirials& virials, const FlowProfile& profile,
                    const std::uint32_t* visit = nullptr);

/// p_i^(c) = (1/(pi d_i^2)) sum_j r_ij . F^(c)_ij (paper, "Real-space organization"), positive in
/// compression; the repulsive and attractive parts of W_i.
std::vector<double> particlePressure(const Particles& p, const ParticleVirials& virials);

/// Names of the scalar time series, in the order of `flatten`.
const std::vector<std::string>& observableNames();
std::vector<double> flatten(const Observables& o);

} // namespace dem
