#pragma once
// Contact-law parameters of the paper's model (section "Model and numerical method").
// Units: kn = 1 sets the force scale, d0 = 1 and m0 = 1 the length and mass scales.
namespace dem {

struct ContactParameters {
    double kn = 1.0;         ///< normal spring constant
    double kt = 1.0;         ///< tangential spring constant
    double mu = 1.0;         ///< interparticle friction coefficient mu_p
    double gamma_n = 1.0;    ///< normal damping rate; eta_n = m_red * gamma_n  [sqrt(kn/m0)]
    double attraction = 0.0; ///< dimensionless a: r_m = (1+a) d_ij, l_c = (1+2a) d_ij

    bool hasAttraction() const { return attraction > 0.0; }
    bool hasDamping() const { return gamma_n > 0.0; }
    bool hasFriction() const { return mu > 0.0 && kt > 0.0; }
    /// Interaction range relative to d_ij.
    double rangeFactor() const { return 1.0 + 2.0 * attraction; }
};

} // namespace dem
