#pragma once
// The paper's contact law split into compile-time policies (section "Model and numerical method").
// Each policy is a small stateless evaluator of branch-free arithmetic on a batch of pairs, one
// pair per SIMD lane (simd/lanes.hpp); the pair kernel (pair_kernel.hpp) combines them with
// `if constexpr`, so an effect a scene does not use is not compiled into its kernel at all.
//
// Sign conventions, shared by every policy: r_ij = r_i - r_j, n_ij = r_ij / r, t_ij = z x n_ij;
// a positive normal force pushes i away from j; forces are "force on i". Units: kn = d0 = m0 = 1.
// Arithmetic follows LAMMPS pair gran/hooke/history operation by operation (including the "ccel"
// form F_n / r), so the dry model agrees with stock LAMMPS to round-off.
#include "libdem/engine/simd/lanes.hpp"

namespace dem::contact {

using simd::Mask;
using simd::VecD;

/// Eq. (fc), first branch: F_c = kn (d_ij - r) for r < r_m, continued with the same slope into the
/// attractive region d_ij < r < r_m. Returned as F_c / r (LAMMPS "ccel" form).
struct LinearRepulsion {
    double kn;
    VecD forceOverR(VecD radsum, VecD r, VecD rinv) const { return kn * (radsum - r) * rinv; }
};

/// No attraction: the interaction range is the contact distance d_ij.
struct NoCohesion {
    static constexpr bool enabled = false;
};

/// Eq. (fc) whole, for a pair closer than l_c = (1+2a) d_ij: F_c = kn (d_ij - r) up to
/// r_m = (1+a) d_ij, then -kn (l_c - r) up to l_c, zero beyond; minimum -a kn d_ij at r_m.
/// Positive F_c repels; units kn d0. r_m lies halfway between d_ij and l_c, so the two branches
/// are one expression, F_c = kn max(d_ij - r, r - l_c), with no branch to take: on contacts
/// (r < d_ij) it is LinearRepulsion's kn (d_ij - r) to the bit. The shell d_ij <= r < l_c
/// exerts no torque and carries no damping or friction.
struct PiecewiseLinearCohesion {
    static constexpr bool enabled = true;
    double kn;
    double one_plus_a;
    double one_plus_2a;

    VecD cutoff(VecD radsum) const { return one_plus_2a * radsum; }
    /// F_c / r (LAMMPS "ccel" form), given l_c = cutoff(radsum).
    VecD forceOverR(VecD radsum, VecD r, VecD rinv, VecD cutoff) const {
        return kn * simd::max(radsum - r, r - cutoff) * rinv;
    }
};

/// No normal dissipation.
struct NoDamping {
    static constexpr bool enabled = false;
    static constexpr bool etaFromMasses = false;
};

/// Eq. (fd): F_d = -eta_n v_n on contacts, eta_n = m_red gamma_n, v_n = (v_i - v_j) . n_ij.
/// Returned as -F_d / r, with vnnr = (v_i - v_j) . r_ij. eta_n depends on the pair alone and is
/// computed once per list build (etaN), with LAMMPS's operations: (meff gamman) vnnr rsqinv.
struct ViscousNormalDamping {
    static constexpr bool enabled = true;
    /// eta_n read from the per-entry table ForceField::prepare fills at each build.
    static constexpr bool etaFromMasses = false;
    double gamma_n;
    template <class T> static T etaN(T m_i, T m_j, double gamma_n) {
        return m_i * m_j / (m_i + m_j) * gamma_n;
    }
    VecD dampOverR(VecD eta_n, VecD vnnr, VecD rsqinv) const { return eta_n * vnnr * rsqinv; }
};

/// The same damping with eta_n computed per pair from the two masses (the same expression, so
/// the same bits): one division more per pair, and 8 bytes less per list entry to stream, which
/// pays where the list no longer fits in the caches (ForceField::kLargeSystemPositions).
struct ViscousNormalDampingFromMasses : ViscousNormalDamping {
    static constexpr bool etaFromMasses = true;
};

/// No tangential force.
struct NoFriction {
    static constexpr bool hasHistory = false;
};

/// Eq. (ft): tangential spring kt on delta = integral of v_t dt while in contact, capped by
/// mu |kn (d_ij - r) + F_d| (attraction excluded). History as in LAMMPS gran/hooke/history: a
/// lab-frame vector s that gains v_t dt each step, is then projected onto the current tangent
/// plane without rescaling (scalar form: delta_new = delta_old cos(dtheta) + v_t dt), and is
/// truncated to kt |s| = mu |F_n| when the cap is exceeded. v_t uses the half-step velocities that
/// velocity Verlet hands to the force evaluation; the lever arm of the torque is the radius.
struct CoulombFriction {
    static constexpr bool hasHistory = true;
    double kt;
    double mu;
    double dt;

    double minus_kt() const { return -kt; }
    double near_cap_factor() const { return (1.0 - 1e-9) * mu * mu; }

    /// LAMMPS's truncation of slipping contacts to the Coulomb cap, for one register of lanes:
    /// fn = mu |F_n| from t = F_n / r * r; a spring that was zero before its rotation (LAMMPS's
    /// shrmag == 0, tested on the squares of sx0, sy0) gives no force.
    [[gnu::always_inline]] void truncate(simd::RegMask near, simd::Reg fs_sq, simd::Reg t,
                                         simd::Reg sx0, simd::Reg sy0, simd::Reg& sx, simd::Reg& sy,
                                         simd::Reg& fs1, simd::Reg& fs2) const {
        if (!simd::any(near)) return;
        const simd::Reg fn = mu * simd::abs(t);
        const simd::RegMask spring_nonzero = (sx0 * sx0 + sy0 * sy0) != 0.0;
        const simd::Reg fs = simd::sqrt(fs_sq);
        const simd::RegMask slipping = fs > fn;
        const simd::Reg scale = fn / (slipping ? fs : simd::Reg{} + 1.0);
        const simd::RegMask rescale = slipping & spring_nonzero;
        sx = rescale ? scale * sx : sx;
        sy = rescale ? scale * sy : sy;
        fs1 = slipping ? (spring_nonzero ? fs1 * scale : simd::Reg{}) : fs1;
        fs2 = slipping ? (spring_nonzero ? fs2 * scale : simd::Reg{}) : fs2;
    }

    /// Advances the springs (sx, sy) of a batch of contacts in place and returns the tangential
    /// force on i in (fs1, fs2). vt1, vt2: tangential relative velocity of the surfaces at the
    /// contact (LAMMPS vtr); normal_force_over_r: the contact's (elastic + dissipative) F_n / r.
    template <bool UpdateHistory>
    void apply(VecD dx, VecD dy, VecD r, VecD rsqinv, VecD vt1, VecD vt2, VecD normal_force_over_r,
               VecD& sx, VecD& sy, VecD& fs1, VecD& fs2) const {
        if constexpr (UpdateHistory) {
            sx += vt1 * dt;
            sy += vt2 * dt;
        }
        const VecD sx0 = sx, sy0 = sy; // before the rotation: LAMMPS's shrmag
        const VecD rsht = (sx * dx + sy * dy) * rsqinv;
        if constexpr (UpdateHistory) {
            sx -= rsht * dx;
            sy -= rsht * dy;
        }
        // -(kt s) and (-kt) s are the same bits: rounding to nearest is symmetric in sign.
        fs1 = minus_kt() * sx;
        fs2 = minus_kt() * sy;
        const VecD fs_sq = fs1 * fs1 + fs2 * fs2;
        const VecD t = normal_force_over_r * r;
        // The Coulomb test |f_s| > f_n needs a square root and the truncation a division; most
        // batches have no lane near the cap, and a margin of 1e-9 on the squares (far above
        // their rounding: fs_sq > (1 - 1e-9) mu^2 t^2) proves it without either. Lanes near the
        // cap take LAMMPS's exact test, a register of lanes at a time.
        const Mask near = fs_sq > near_cap_factor() * (t * t);
        if (!simd::any(near)) return;
        truncate(near.lo, fs_sq.lo, t.lo, sx0.lo, sy0.lo, sx.lo, sy.lo, fs1.lo, fs2.lo);
        truncate(near.hi, fs_sq.hi, t.hi, sx0.hi, sy0.hi, sx.hi, sy.hi, fs1.hi, fs2.hi);
    }
};

} // namespace dem::contact
