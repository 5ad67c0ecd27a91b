#include "lastmile/core/MovingObstacle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lastmile
{
    ScriptedTrajectory::ScriptedTrajectory(std::vector<Waypoint> waypoints) : waypoints_(std::move(waypoints))
    {
        for (const Waypoint &w : waypoints_)
            if (!std::isfinite(w.t) || !isFinite(w.pose))
                throw std::invalid_argument("scripted trajectory: waypoint time and pose must be finite");
        for (std::size_t i = 1; i < waypoints_.size(); ++i)
            if (!(waypoints_[i].t > waypoints_[i - 1].t))
                throw std::invalid_argument("scripted trajectory: waypoint times must be strictly increasing");
    }

    Pose2 ScriptedTrajectory::poseAt(double t) const
    {
        if (waypoints_.empty())
            return {};
        // A NaN time would make the search below run off the end.
        if (std::isnan(t))
            throw std::invalid_argument("scripted trajectory: time is NaN");
        if (t <= waypoints_.front().t)
            return waypoints_.front().pose;
        if (t >= waypoints_.back().t)
            return waypoints_.back().pose;
        const auto next = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                           [](double tt, const Waypoint &w) { return tt < w.t; });
        const Waypoint &b = *next;
        const Waypoint &a = *(next - 1);
        const double u = (t - a.t) / (b.t - a.t);
        return {a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y),
                normalizeAngle(a.pose.theta + u * angleDifference(b.pose.theta, a.pose.theta))};
    }

    Eigen::Vector2d ScriptedTrajectory::velocityAt(double t) const
    {
        if (std::isnan(t))
            throw std::invalid_argument("scripted trajectory: time is NaN");
        if (waypoints_.size() < 2 || t < waypoints_.front().t || t >= waypoints_.back().t)
            return Eigen::Vector2d::Zero();
        const auto next = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                           [](double tt, const Waypoint &w) { return tt < w.t; });
        const Waypoint &b = *next;
        const Waypoint &a = *(next - 1);
        return Eigen::Vector2d(b.pose.x - a.pose.x, b.pose.y - a.pose.y) / (b.t - a.t);
    }
} // namespace lastmile
