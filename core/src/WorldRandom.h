#pragma once

#include <algorithm>
#include <random>

#include <Eigen/Core>

namespace lastmile::detail
{
    /** Uniform in [0, 1) from the generator's top 53 bits: identical on every standard library. */
    inline double unit(std::mt19937_64 &rng)
    {
        return static_cast<double>(rng() >> 11) * 0x1.0p-53;
    }

    /** Uniform in [lo, hi). */
    inline double uniform(std::mt19937_64 &rng, double lo, double hi)
    {
        return lo + (hi - lo) * unit(rng);
    }

    /** Uniform integer in [lo, hi]. */
    inline int uniformInt(std::mt19937_64 &rng, int lo, int hi)
    {
        return std::min(hi, lo + static_cast<int>(unit(rng) * (hi - lo + 1)));
    }

    /** Distance from \e p to the segment from \e a along unit direction \e u for \e length. */
    inline double distanceToLane(const Eigen::Vector2d &p, const Eigen::Vector2d &a, const Eigen::Vector2d &u,
                                 double length)
    {
        const double along = std::clamp((p - a).dot(u), 0.0, length);
        return (p - (a + along * u)).norm();
    }
} // namespace lastmile::detail
