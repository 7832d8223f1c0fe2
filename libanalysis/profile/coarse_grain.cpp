#include "libanalysis/profile/coarse_grain.hpp"

#include <algorithm>
#include <numbers>
#include <stdexcept>

namespace dem::analysis {

GaussianKernel::GaussianKernel(double width)
    : w_(width), c_(kCutoffWidths * width), s_(std::numbers::sqrt2 * width) {
    if (!(width > 0.0) || !std::isfinite(width))
        throw std::invalid_argument("the kernel width must be a positive number");
    norm_ = std::erf(c_ / s_);
    tail_ = c_ * norm_ + s_ * std::numbers::inv_sqrtpi * std::exp(-(c_ * c_) / (s_ * s_));
}

double GaussianKernel::density(double u) const {
    if (!(std::fabs(u) < c_)) return 0.0;
    return std::exp(-0.5 * (u * u) / (w_ * w_)) / (std::sqrt(2.0 * std::numbers::pi) * w_ * norm_);
}

double GaussianKernel::cumulative(double u) const {
    if (u <= -c_) return 0.0;
    if (u >= c_) return 1.0;
    return 0.5 + 0.5 * std::erf(u / s_) / norm_;
}

double GaussianKernel::cumulativeIntegral(double u) const {
    if (u <= -c_) return 0.0;
    if (u >= c_) return u;
    // int erf(t/s) dt = t erf(t/s) + (s/sqrt(pi)) exp(-t^2/s^2) =: A(t); Phi = (erf + E) / 2E.
    const double a =
        u * std::erf(u / s_) + s_ * std::numbers::inv_sqrtpi * std::exp(-(u * u) / (s_ * s_));
    return (a - tail_ + norm_ * (u + c_)) / (2.0 * norm_);
}

double GaussianKernel::lineCumulative(double u, double r) const {
    const double a = std::min(u, u + r), b = std::max(u, u + r);
    if (b <= -c_) return 0.0;
    if (a >= c_) return 1.0;
    if (std::fabs(r) < 1e-3 * w_) {
        // (Psi(u + r) - Psi(u)) / r would lose digits to cancellation: the mean of Phi over
        // [u, u + r] by 3-point Gauss-Legendre instead (error O(r^2 psi(c) / w) at the cutoff's
        // jump, O(r^6) elsewhere).
        const double mid = u + 0.5 * r, half = 0.5 * r * std::sqrt(0.6);
        return (5.0 * cumulative(mid - half) + 8.0 * cumulative(mid) +
                5.0 * cumulative(mid + half)) /
               18.0;
    }
    return (cumulativeIntegral(u + r) - cumulativeIntegral(u)) / r;
}

} // namespace dem::analysis
