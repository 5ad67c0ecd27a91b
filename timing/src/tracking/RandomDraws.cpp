#include "lastmile/timing/tracking/RandomDraws.h"

#include <cmath>

namespace lastmile::timing
{
    double standardNormal(std::mt19937_64 &rng)
    {
        const double u1 = 1.0 - uniform01(rng); // (0, 1]: log(u1) is finite
        const double u2 = uniform01(rng);
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
    }

    std::uint64_t uniformIndex(std::mt19937_64 &rng, std::uint64_t n)
    {
        const auto k = static_cast<std::uint64_t>(uniform01(rng) * static_cast<double>(n));
        return k < n ? k : n - 1;
    }
} // namespace lastmile::timing
