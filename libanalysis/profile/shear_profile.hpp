#pragma once
// Coarse-grained fields across the gradient direction y, averaged over the frames of a strain
// window in the frame of the box (coarse_grain.hpp: the kernel and the cells). Per frame, with
// psi the kernel and the sums over particles i and their periodic images:
//   rho(y)   = sum m_i psi / lx                      mass density            [m0 / d0^2]
//   j_x(y)   = sum m_i v_x,i psi / lx                momentum density; an image a period below
//              (above) moves with v_x - u (v_x + u), u = Frame::shear_velocity = rate ly
//   phi(y)   = sum pi a_i^2 psi / lx                 area fraction (a_i the radius)
//   n(y)     = sum psi / lx; omega(y) = sum omega_i psi / (lx n); tau_rms^2 = sum tau_i^2 psi/(lx
//   n) sigma^c  = -(1/lx) sum_pairs r_ij (x) F_ij int_0^1 psi(y - y_i + s r_ij,y) ds   (MercuryCG's
//              contact stress along the branch vector, the paper's eq. (stress) sign and index
//              order: sigma_ab = -sum r_a F_b, so sigma_xy > 0 in shear along +x with gradient +y)
//   sigma^k  = -(1/lx) sum_i m_i dv_i (x) dv_i psi, dv_i = (v_x,i - V_x(y_i), v_y,i), V_x(y_i) the
//              frame's kernel velocity at the particle (point value, mass weighted)
// r_ij = r_i - image(r_j) by the Lees-Edwards minimum image, F_ij the force on i from j:
// (F_c + F_d) n_ij + F_t. Stress in kn (force per length). The window average averages each
// density over the frames; V_x = <j_x> / <rho>, omega and tau_rms from <n>-weighted sums.
// sigma_yx (the x-force across a line of constant y) is the component that x-momentum balance
// makes uniform in y in steady shear; sigma_xy (the paper's shear stress) equals it on average by
// the balance of angular momentum.
#include "libanalysis/frame_pass.hpp"
#include "libanalysis/profile/coarse_grain.hpp"

#include "libdem/core/observables.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace dem::analysis {

class ShearProfile : public FramePass {
public:
    /// `width`: the kernel's w [d0]; `cells`: the number of cells, 0 for the fewest whose spacing
    /// is at most w / 2.
    explicit ShearProfile(double width, std::size_t cells = 0);

    void prepare(const FrameWindow& window) override;
    /// Throws std::invalid_argument when the box differs from the first frame's.
    void frame(const Frame& frame, double strain) override;
    void conclude() override;

    const GaussianKernel& kernel() const { return kernel_; }
    const ProfileGrid& grid() const { return grid_; }
    std::size_t frames() const { return frames_; }
    std::size_t framesWithPairs() const { return pair_frames_; }
    std::size_t particles() const { return particles_; } ///< of the last frame
    /// Whether every frame had its pairs: without, the contact stress is not known.
    bool hasContactStress() const { return frames_ > 0 && pair_frames_ == frames_; }
    double shearVelocity() const { return shear_velocity_; } ///< mean over the frames

    // The window averages, one value per cell (after conclude()).
    const std::vector<double>& massDensity() const { return rho_; }
    const std::vector<double>& velocity() const { return vx_; } ///< V_x = <j_x> / <rho>
    /// dV_x/dy by central differences on the cells, V_x continued periodically with the jump u.
    const std::vector<double>& shearRate() const { return rate_; }
    const std::vector<double>& packingFraction() const { return phi_; }
    const std::vector<double>& spin() const { return omega_; }
    const std::vector<double>& torqueRms() const { return tau_rms_; }
    /// The stress parts as StressTensor (xy = the paper's sigma_xy, yx = sigma_yx).
    const std::vector<StressTensor>& contactStress() const { return contact_; }
    const std::vector<StressTensor>& kineticStress() const { return kinetic_; }

private:
    GaussianKernel kernel_;
    std::size_t requested_cells_;
    ProfileGrid grid_;
    double lx_ = 0.0;
    std::size_t frames_ = 0, pair_frames_ = 0, particles_ = 0;
    double shear_velocity_ = 0.0;
    std::vector<double> rho_, jx_, phi_, number_, omega_, tau2_, vx_, rate_, tau_rms_;
    std::vector<StressTensor> contact_, kinetic_;
    // The fine grid (coarse_grain.hpp), its tables and the per-frame node deposits.
    FineGrid fine_;
    KernelTables tables_;
    std::vector<LineNode> cell_line_, point_line_;
    std::vector<std::array<double, 6>> particle_nodes_; ///< m, m v_x, area, 1, omega, tau^2
    std::vector<std::array<double, 3>> kinetic_nodes_;  ///< -m dv_x^2, -m dv_x dv_y, -m dv_y^2
    std::vector<std::array<double, 4>> contact_nodes_;  ///< -r_x F_x, -r_x F_y, -r_y F_x, -r_y F_y
    std::vector<double> node_mass_, node_momentum_, v_at_;
};

/// V_x at each particle of a frame, in particle order: sum_j m_j v_x,j psi(y_i - y_j) / sum_j m_j
/// psi(y_i - y_j) over every j and its periodic images (an image a period above moves with
/// v_x + shear_velocity), psi evaluated at the point (not cell averaged), discretised on `fine`:
/// the masses and momenta assigned to the nodes (linear weights), the point sums at the nodes
/// (psi of the node distances) and both sums interpolated linearly to y_i (coarse_grain.hpp:
/// psi_eff is the bilinear interpolant of psi, pointErrorBound).
std::vector<double> velocityAtParticles(const Frame& frame, const GaussianKernel& kernel,
                                        const FineGrid& fine);

/// The relative spread of a profile: the standard deviation over the cells divided by |mean|.
double relativeSpread(const std::vector<double>& field);

/// The width of the narrowest band [y, y + W] over which V_x rises by `fraction` of the jump
/// `jump` across one period: V_x at the cell centres (spacing h), linear between them and
/// continued periodically as V_x(y + ly) = V_x(y) + jump; the band starts at a cell centre. For
/// affine flow W = fraction * ly. NaN when jump is 0.
double bandWidth(const std::vector<double>& velocity, double spacing, double jump, double fraction);

} // namespace dem::analysis
