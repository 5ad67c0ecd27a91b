#pragma once

#include <cmath>

namespace lastmile
{
    /** \brief A planar pose: position (m) and heading (rad, counter-clockwise from +x). */
    struct Pose2
    {
        double x{0.0};
        double y{0.0};
        double theta{0.0};
    };

    /** \brief Wrap an angle into (-pi, pi]. */
    double normalizeAngle(double angle);

    /** \brief Signed smallest rotation that takes heading \e from to heading \e to, in (-pi, pi]. */
    double angleDifference(double to, double from);

    /** \brief The pose \e local, given in the frame of \e base, expressed in the world frame. */
    Pose2 compose(const Pose2 &base, const Pose2 &local);

    /** \brief The pose \e target expressed in the frame of \e base (inverse of compose()). */
    Pose2 relativePose(const Pose2 &base, const Pose2 &target);

    /** \brief True when x, y and theta are all finite numbers. */
    bool isFinite(const Pose2 &pose);
} // namespace lastmile
