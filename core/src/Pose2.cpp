#include "lastmile/core/Pose2.h"

namespace lastmile
{
    double normalizeAngle(double angle)
    {
        if (angle > -M_PI && angle <= M_PI)
            return angle; // the common case; std::remainder is slow and returns the same value here
        // One turn off (a heading plus or minus pi, a difference of two headings): the nearest multiple
        // of 2 pi is +-2 pi, and the subtraction is exact (Sterbenz), so this is remainder's value.
        if (angle > M_PI && angle < 2.5 * M_PI)
            return angle - 2.0 * M_PI;
        if (angle <= -M_PI && angle > -2.5 * M_PI)
            return angle + 2.0 * M_PI;
        double a = std::remainder(angle, 2.0 * M_PI); // in [-pi, pi]
        if (a <= -M_PI)
            a += 2.0 * M_PI;
        return a;
    }

    double angleDifference(double to, double from)
    {
        return normalizeAngle(to - from);
    }

    Pose2 compose(const Pose2 &base, const Pose2 &local)
    {
        const double c = std::cos(base.theta), s = std::sin(base.theta);
        return {base.x + c * local.x - s * local.y, base.y + s * local.x + c * local.y,
                normalizeAngle(base.theta + local.theta)};
    }

    Pose2 relativePose(const Pose2 &base, const Pose2 &target)
    {
        const double c = std::cos(base.theta), s = std::sin(base.theta);
        const double dx = target.x - base.x, dy = target.y - base.y;
        return {c * dx + s * dy, -s * dx + c * dy, angleDifference(target.theta, base.theta)};
    }

    bool isFinite(const Pose2 &pose)
    {
        return std::isfinite(pose.x) && std::isfinite(pose.y) && std::isfinite(pose.theta);
    }
} // namespace lastmile
