#pragma once
// The sampled observables of the paper (section "Results") as plain values: stress (eq. stress)
// and its decomposition, coordination z, tau_rms, Omega (eq. omega), C_tau (eq. ctau), energies.
// Sign convention: sigma = -(1/A)[kinetic + virial], so compression gives
// p = -(sigma_xx + sigma_yy)/2 > 0 and shear flow along +x with gradient +y gives sigma_xy > 0
// (LAMMPS pxy = -sigma_xy). Units: kn/d0 (2D stress = force per length). The engine computes them
// (engine/observe/measure.hpp); the run file stores them by the names below.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dem {

/// The parts of the pair virial, by the force that carries it.
enum class VirialPart : int { Repulsive = 0, Attractive = 1, Dissipative = 2, Tangential = 3 };
inline constexpr int kVirialPartCount = 4;
inline constexpr std::array<const char*, kVirialPartCount> kVirialPartNames = {
    "repulsive", "attractive", "dissipative", "tangential"};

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

/// Bins of the mean-flow profile V_x(y) of the kinetic stress by default (profile-bins = 0): bins
/// about 2 d0 wide.
inline int defaultProfileBins(double ly) {
    const int bins = static_cast<int>(ly / 2.0); // floor: ly > 0
    return bins > 1 ? bins : 1;
}

/// What the particles alone give of a sample: the kinetic stress (eq. stress, -(1/A) sum m dv dv
/// with dv relative to the mass-weighted V_x(y) of `bins` equal slabs of [ylo, ylo + ly)), the
/// energies, and the sums behind Omega and tau_rms. `visit`: the order of the sums (indices into
/// `p`; null: storage order), so that their bits do not depend on how the particles are stored.
struct ParticleSums {
    StressTensor kinetic{};
    double kinetic_energy = 0.0, fluctuating_kinetic_energy = 0.0, rotational_energy = 0.0;
    double spin_sum = 0.0;  ///< sum omega_i
    double torque_sq = 0.0; ///< sum tau_i^2
};
struct Particles;
ParticleSums particleSums(const Particles& p, double ylo, double ly, double area, int bins,
                          const std::uint32_t* visit = nullptr);

/// The rest of a sample once its virial parts are in `o`: the kinetic part and the energies from
/// `sums`, the total stress as the sum of the five parts, z = contact_ends / N (each contact has
/// two ends), tau_rms, and Omega = <omega_i> / (-rate/2) (NaN without shear).
void completeSample(Observables& o, const ParticleSums& sums, std::size_t particles,
                    double contact_ends, double rate);

/// The series that gives each sample's strain (the first of observableNames()).
inline constexpr const char* kStrainSeries = "strain";

/// Names of the scalar time series, in the order of `flatten`.
const std::vector<std::string>& observableNames();
std::vector<double> flatten(const Observables& o);

} // namespace dem
