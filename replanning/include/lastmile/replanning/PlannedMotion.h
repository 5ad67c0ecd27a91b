#pragma once

#include <vector>

#include "lastmile/core/Pose2.h"
#include "lastmile/core/Trajectory.h"
#include "lastmile/ompl_ext/spaces/CurveSegment.h"

namespace lastmile::replanning
{
    /** \brief The car's state on its path at one instant. */
    struct CarState
    {
        double t{0.0};
        Pose2 pose;
        double kappa{0.0};
        double pathS{0.0}; ///< arc length along the current path's segments, m
        double v{0.0};     ///< signed speed, m/s: negative while the car drives a reversed stretch
        double a{0.0};     ///< signed acceleration dv/dt, m/s^2
    };

    /** \brief One knot of a motion along a path: time, path arc length and the speed along it. */
    struct MotionKnot
    {
        double t{0.0};
        double s{0.0};
        double v{0.0}; ///< ds/dt >= 0, m/s: the magnitude; the direction is that of the path there
    };

    /** \brief True when the stretch of \e segments from arc length \e s on is driven backwards (at a
        junction: the segment that starts there). */
    bool reversedAt(const std::vector<CurveSegment> &segments, double s);

    /** \brief The arc length of the first cusp of \e segments after \e s (where the direction changes),
        or the path's end when none follows. */
    double nextCuspOrEnd(const std::vector<CurveSegment> &segments, double s);

    /**
     * \brief What the car executes: a path (curve segments) and a timing as knots (t, s, v).
     *
     * Between two knots s(t) is the cubic Hermite of their (s, v). The timing library's rows lie on
     * one cubic per path segment and include every node time, and braking at constant deceleration is
     * a quadratic, so this reproduces both motions exactly. After the last knot the car stands.
     * A path may have cusps (reversed segments): the knots' s and v stay the distance driven and its
     * rate, and stateAt() signs v and a by the direction of the stretch the car is on.
     */
    class PlannedMotion
    {
    public:
        PlannedMotion() = default;
        PlannedMotion(std::vector<CurveSegment> segments, std::vector<MotionKnot> knots);

        /** \brief The motion of a timing-library trajectory (signed v) whose rows' s is measured from \e s0. */
        static PlannedMotion fromTrajectory(std::vector<CurveSegment> segments, const Trajectory &rows, double s0);

        /** \brief Braking at \e decel from \e state (its signed speed) to a stop along the same path, at
            the latest at the next cusp (rows <= \e dt apart). */
        PlannedMotion braking(const CarState &state, double decel, double dt = 0.05) const;

        /**
         * \brief The state at time \e t (held at the first knot before it; standing from the last on).
         *
         * At a knot's time (the first included) a is that of the piece starting there: the
         * acceleration the car drives with from \e t on.
         */
        CarState stateAt(double t) const;

        bool empty() const { return knots_.empty(); }
        double endTime() const { return knots_.empty() ? 0.0 : knots_.back().t; }
        const std::vector<CurveSegment> &segments() const { return segments_; }
        const std::vector<MotionKnot> &knots() const { return knots_; }
        /** \brief Arc length of the path, m. */
        double pathLength() const;

    private:
        std::vector<CurveSegment> segments_;
        std::vector<MotionKnot> knots_;
    };
} // namespace lastmile::replanning
