#pragma once
// How thick the skin of the next neighbour list is. A fixed skin suits systems whose data fit in
// the caches. Beyond them an old list costs more per step than a fresh one (its rows, and the
// kernel order of the particles, age as the particles move), so a thinner skin rebuilt more often
// pays for its builds. But a thin skin at a high rate rebuilds all the time and costs more than it
// saves. So a large system's skin follows how long its last list lived: a function of the
// trajectory alone (never of timings), the same on any thread count and, since the checkpoint
// records the skin in use, after a restart (docs/architecture.md, "A skin that follows the list's
// lifetime"; the measurements: docs/notes/2026-12-performance-experiments.md, the same heading).
// Units: d0 for skins, steps for lifetimes.
#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace dem {

struct SkinPolicy {
    /// Lists live about this many steps when the skin adapts: lists that lived longer ran slower,
    /// builds included, and a shorter target gained nothing (the skin then sits at kThinnest).
    static constexpr std::int64_t kTargetLifetime = 400;
    /// The thinnest skin it picks [d0]: the thinnest measured (thinner was not tried).
    static constexpr double kThinnest = 0.05;
    /// Systems of this many particles and more adapt their skin: the smallest size measured at
    /// which a thin skin gained on one thread and cost two threads nothing. In the caches two
    /// threads lose by it, a build being a larger share of their step.
    static constexpr std::size_t kAdaptiveFrom = 32768;

    /// The first list's skin where it adapts [d0]: no lifetime is known yet; 0.1 beat 0.3 at every
    /// large size measured at rates up to 1e-3, and a faster flow's lists grow from it within a
    /// few builds.
    static constexpr double kFirst = 0.1;

    double largest = 0.3; ///< the scene's `skin`, which no list exceeds
    bool adaptive = false;
    std::int64_t target_lifetime = kTargetLifetime; ///< steps (tests shorten it)

    /// The skin of the first list.
    double first() const { return adaptive ? std::min(kFirst, largest) : largest; }
    /// The skin of the list built after one of skin `current` lived `lifetime` steps: scaled by
    /// target_lifetime / lifetime (a list lives about in proportion to its skin), by at most a
    /// factor 2 either way per build, within [kThinnest, largest]. Fixed: `largest`.
    double next(double current, std::int64_t lifetime) const {
        if (!adaptive) return largest;
        const double ratio = static_cast<double>(target_lifetime) /
                             static_cast<double>(std::max<std::int64_t>(lifetime, 1));
        const double scaled = current * std::clamp(ratio, 0.5, 2.0);
        return std::clamp(scaled, std::min(kThinnest, largest), largest);
    }
};

} // namespace dem
