#include "lastmile/timing/MinimumTraversalTime.h"

#include <cmath>
#include <limits>

namespace lastmile::timing
{
    double minimumTraversalTime(double length, double v0, const MotionLimits &limits)
    {
        const double a = limits.maxAccel, vmax = limits.maxSpeed;
        if (!(length > 0.0) || v0 < 0.0 || v0 > vmax || v0 * v0 > 2.0 * a * length)
            return std::numeric_limits<double>::infinity();
        // Peak speed where the forward curve v^2 = v0^2 + 2 a s meets the backward one v^2 = 2 a (L - s).
        const double peak2 = 0.5 * (v0 * v0 + 2.0 * a * length);
        if (peak2 <= vmax * vmax)
        {
            const double vp = std::sqrt(peak2);
            return (vp - v0) / a + vp / a;
        }
        const double accelDist = (vmax * vmax - v0 * v0) / (2.0 * a);
        const double brakeDist = vmax * vmax / (2.0 * a);
        return (vmax - v0) / a + vmax / a + (length - accelDist - brakeDist) / vmax;
    }
} // namespace lastmile::timing
