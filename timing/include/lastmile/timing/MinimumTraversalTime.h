#pragma once

#include "lastmile/timing/SegmentMotion.h"

namespace lastmile::timing
{
    /**
     * \brief The obstacle-free minimum time to drive arc length \e length from speed \e v0 to rest
     * with 0 <= v <= vmax and |a| <= amax: the forward (accelerate) / backward (brake) pass, which
     * without intermediate speed limits is the trapezoidal (or triangular) profile.
     * Returns +infinity when the car cannot stop within \e length (v0^2 > 2 amax length) or v0 > vmax.
     */
    double minimumTraversalTime(double length, double v0, const MotionLimits &limits);
} // namespace lastmile::timing
