#pragma once

#include <string>
#include <vector>

#include "lastmile/core/Trajectory.h"
#include "lastmile/core/VehicleParams.h"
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
     * Reversing: the speed at every cusp is 0, the segment after a cusp starts after the dwell
     * (t_{i+1} - t_i - dwell is its motion's duration), and a reversed segment's limit is maxReverseSpeed.
     */
    TimingCheck verifyTiming(const TimingProblemData &data, const std::vector<double> &t, const std::vector<double> &v,
                             double tolerance = 1e-9);

    /** \brief What verifyTrajectory() allows between two rows. */
    struct TrajectoryCheckOptions
    {
        double timeStep{0.1};          ///< s, largest time between rows
        double distanceStep{0.1};      ///< m, largest arc length between rows
        double headingTolerance{1e-3}; ///< rad per row step, of dtheta against kappa times the signed distance
        double tolerance{1e-9};        ///< of the speed and acceleration limits
    };

    /**
     * \brief Independent check of a dense trajectory (the trajectory file's rows) against \e vehicle:
     * t strictly increasing, rows at most timeStep and distanceStep apart, s non-decreasing,
     * -maxReverseSpeed <= v <= maxSpeed (never negative for a forward-only vehicle), |a| <= maxAccel,
     * the speed never changes sign between two rows without a row at rest (the car stops at a cusp),
     * the heading turns by kappa times the signed distance driven (dtheta/dt = v kappa, the trapezoid
     * of kappa over the step) and the curvature does not change while the car stands (two rows at rest at one s).
     */
    TimingCheck verifyTrajectory(const lastmile::Trajectory &rows, const VehicleParams &vehicle,
                                 const TrajectoryCheckOptions &options = {});
} // namespace lastmile::timing
