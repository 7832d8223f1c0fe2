#include "libanalysis/profile/coarse_grain.hpp"

#include <numbers>
#include <stdexcept>

namespace dem::analysis {

GaussianKernel::GaussianKernel(double width)
    : w_(width), c_(kCutoffWidths * width), s_(std::numbers::sqrt2 * width) {
    if (!(width > 0.0) || !std::isfinite(width))
        throw std::invalid_argument("the kernel width must be a positive number");
    norm_ = std::erf(c_ / s_);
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

double GaussianKernel::maxSlope() const {
    return density(0.0) * std::exp(-0.5) / w_;
}
double GaussianKernel::maxCurvature() const {
    return density(0.0) / (w_ * w_);
}
double GaussianKernel::edge() const {
    return density(0.0) * std::exp(-0.5 * kCutoffWidths * kCutoffWidths);
}

FineGrid FineGrid::of(const ProfileGrid& grid, double width) {
    const double per = std::ceil(kFineNodesPerWidth * grid.spacing() / width * (1.0 - 1e-12));
    FineGrid g;
    g.ylo = grid.ylo;
    g.ly = grid.ly;
    g.per_cell = static_cast<std::size_t>(std::max(1.0, per));
    g.nodes = grid.cells * g.per_cell;
    return g;
}

double fractionErrorBound(const GaussianKernel& k, double hf) {
    return hf * hf * k.maxSlope() / 4.0 + hf * k.edge() / 2.0;
}

double pointErrorBound(const GaussianKernel& k, double hf, bool at_cutoff) {
    if (at_cutoff) return k.density(std::max(0.0, k.cutoff() - 2.0 * hf));
    return hf * hf * k.maxCurvature() / 4.0;
}

std::vector<LineNode> lineNodes(const FineGrid& g, std::int64_t lo, std::int64_t hi) {
    std::vector<LineNode> out;
    out.reserve(static_cast<std::size_t>(std::max<std::int64_t>(0, hi - lo + 1)));
    for (std::int64_t a = lo; a <= hi; ++a)
        addToNode(g, a, 0.0, [&](std::size_t node, std::int64_t image, double) {
            out.push_back({node, static_cast<double>(image)});
        });
    return out;
}

KernelTables::KernelTables(const GaussianKernel& kernel, const FineGrid& fine) {
    const double hf = fine.spacing(), c = kernel.cutoff();
    const auto per = static_cast<std::int64_t>(fine.per_cell);
    cell_first = static_cast<std::int64_t>(std::floor(-c / hf));
    const auto cell_last = per + static_cast<std::int64_t>(std::ceil(c / hf));
    for (std::int64_t m = cell_first; m <= cell_last; ++m)
        cell.push_back(kernel.cumulative(static_cast<double>(per - m) * hf) -
                       kernel.cumulative(static_cast<double>(-m) * hf));
    reach = static_cast<std::int64_t>(std::floor(c / hf));
    for (std::int64_t m = -reach; m <= reach; ++m)
        point.push_back(kernel.density(static_cast<double>(m) * hf));
}

} // namespace dem::analysis
