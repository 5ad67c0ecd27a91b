#pragma once

#include "lastmile/timing/TimeInterval.h"

namespace lastmile::timing
{
    /** \brief Speed and acceleration limits of the motion along the path. */
    struct MotionLimits
    {
        double maxSpeed{3.0}; ///< m/s
        double maxAccel{1.0}; ///< |a| limit, m/s^2

        /** \brief Both limits scaled by (1 - margin): what the solvers aim at, so rounding stays inside. */
        MotionLimits shrunk(double margin) const { return {maxSpeed * (1.0 - margin), maxAccel * (1.0 - margin)}; }
    };

    /**
     * \brief The motion along one path segment: arc length \e ds covered in time \e dt, speed \e v0 at
     * its start and \e v1 at its end.
     *
     * The arc length s(tau) is the cubic Hermite (Bezier) curve with those end values and slopes:
     * the speed is the quadratic Bezier with control speeds (v0, c, v1), c = 3 ds/dt - v0 - v1,
     * and the acceleration is linear from 2(c - v0)/dt to 2(v1 - c)/dt. Hence (convex hull of the
     * control points) 0 <= v0, c, v1 <= vmax and |start/end acceleration| <= amax imply
     * 0 <= v(tau) <= vmax and |a(tau)| <= amax everywhere on the segment: the constraints the
     * optimiser enforces are sufficient for the continuous limits. Constant acceleration is the
     * special case c = (v0 + v1)/2; waiting is v0 = v1 = 0 with a long dt (a slow creep).
     */
    struct SegmentMotion
    {
        double ds{0.0};
        double dt{1.0};
        double v0{0.0};
        double v1{0.0};

        /** \brief Middle control speed c of the speed Bezier. */
        double controlSpeed() const { return 3.0 * ds / dt - v0 - v1; }
        double startAcceleration() const { return 2.0 * (controlSpeed() - v0) / dt; }
        double endAcceleration() const { return 2.0 * (v1 - controlSpeed()) / dt; }

        /** \brief Arc length covered after time tau in [0, dt]. */
        double distanceAt(double tau) const;
        double speedAt(double tau) const;
        double accelerationAt(double tau) const;

        /** \brief Largest violation of the sufficient limits (<= 0 when they all hold). */
        double limitViolation(const MotionLimits &limits) const;
    };

    /**
     * \brief All durations dt for which the segment (ds, v0, v1) satisfies the sufficient limits
     * of SegmentMotion, as a sorted list of intervals (the last may end at +infinity).
     * Exact: every limit is a polynomial inequality of degree <= 2 in 1/dt.
     */
    IntervalList feasibleDurations(double ds, double v0, double v1, const MotionLimits &limits);

    /** \brief feasibleDurations() has at most this many intervals (four sets of <= 2 pieces in 1/dt). */
    constexpr int MAX_DURATION_INTERVALS = 3;

    /**
     * \brief feasibleDurations() without allocation (the layered search calls it thousands of times):
     * writes the intervals to \e out and returns how many there are.
     */
    int feasibleDurations(double ds, double v0, double v1, const MotionLimits &limits,
                          TimeInterval out[MAX_DURATION_INTERVALS]);

    /** \brief Range of end speeds reachable from v0 over ds with |a| <= amax and 0 <= v <= vmax. */
    TimeInterval reachableEndSpeeds(double ds, double v0, const MotionLimits &limits);
} // namespace lastmile::timing
