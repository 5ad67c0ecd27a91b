#pragma once

#include <cstdint>
#include <random>

namespace lastmile::timing
{
    /*
     * Platform-independent random draws: std::normal_distribution and std::shuffle are
     * implementation-defined, so the same seed would give different noise with another standard
     * library. These use only std::mt19937_64's raw output, which the standard fixes.
     */

    /** \brief Uniform in [0, 1), from the top 53 bits of one draw. */
    inline double uniform01(std::mt19937_64 &rng)
    {
        return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
    }

    /** \brief A standard normal variate (Box-Muller, two uniform draws per call). */
    double standardNormal(std::mt19937_64 &rng);

    /** \brief Uniform integer in [0, n) for n >= 1 (multiply-shift of a 53-bit draw; bias < n / 2^53). */
    std::uint64_t uniformIndex(std::mt19937_64 &rng, std::uint64_t n);
} // namespace lastmile::timing
