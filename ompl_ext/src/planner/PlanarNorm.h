#pragma once

#include <cmath>

namespace lastmile
{
    /** |(x, y)| without std::hypot's overflow care (slow; planar coordinates here never overflow). */
    inline double planarNorm(double x, double y)
    {
        return std::sqrt(x * x + y * y);
    }
} // namespace lastmile
