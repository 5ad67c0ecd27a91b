#pragma once

#include <string>
#include <vector>

#include "lastmile/timing/TimingProblemData.h"

namespace lastmile::timing
{
    /** \brief Outcome of verifyTiming(). */
    struct TimingCheck
    {
        bool ok{false};
        double maxViolation{0.0}; ///< largest violation found, in the constraint's unit (s, m/s, m/s^2)
        std::string reason;       ///< the first violated constraint, empty when ok
    };

    /**
     * \brief Independent check of a timing against every hard constraint with the TRUE limits:
     * start speed, departure t_0 not before the start time (later only for a car at rest, whose
     * start pose must then be safe over [startTime, t_0]: inside one interval of startPoseSafe),
     * rest at the goal, strictly increasing times, [t_i, t_{i+1}] inside one safe interval of
     * segment i, arrival within the horizon, and the segment's speed and acceleration limits in
     * closed form: the speed is a quadratic Bezier in time with control values v_i, c, v_{i+1}, so
     * those three in [0, vmax] bound it (sufficient, slightly conservative: the curve's peak may lie
     * below c), and the acceleration is linear in time, so its two end values bound it exactly.
     */
    TimingCheck verifyTiming(const TimingProblemData &data, const std::vector<double> &t, const std::vector<double> &v,
                             double tolerance = 1e-9);
} // namespace lastmile::timing
