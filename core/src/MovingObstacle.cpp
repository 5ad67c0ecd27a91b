#include "lastmile/core/MovingObstacle.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"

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

    std::vector<Eigen::Vector2d> coveringPolygon(const ObstacleShape &shape, const Pose2 &pose)
    {
        std::vector<Circle> circles{{Eigen::Vector2d(pose.x, pose.y), shape.radius}};
        if (shape.type == ObstacleShape::Type::Box)
            circles = CircleFootprint(shape.length, shape.width).circlesAt(pose);
        constexpr int SIDES = 16;
        const double apothemToVertex = 1.0 / std::cos(M_PI / SIDES);
        std::vector<Eigen::Vector2d> points;
        for (const Circle &c : circles)
            for (int i = 0; i < SIDES; ++i)
            {
                const double a = 2.0 * M_PI * i / SIDES;
                points.push_back(c.centre + c.radius * apothemToVertex * Eigen::Vector2d(std::cos(a), std::sin(a)));
            }
        return convexHull(std::move(points));
    }

    std::vector<std::vector<Eigen::Vector2d>> sweptFootprints(const MovingObstacle &obstacle, double t0, double t1,
                                                              double pieceDuration)
    {
        if (!std::isfinite(t0) || !std::isfinite(t1) || t1 < t0 || !std::isfinite(pieceDuration) ||
            !(pieceDuration > 0.0))
            throw std::invalid_argument("sweptFootprints: need finite t0 <= t1 and a positive piece duration");
        const int pieces = std::max(1, static_cast<int>(std::ceil((t1 - t0) / pieceDuration)));
        std::vector<std::vector<Eigen::Vector2d>> out;
        for (int i = 0; i < pieces; ++i)
        {
            const double ta = t0 + (t1 - t0) * i / pieces, tb = t0 + (t1 - t0) * (i + 1) / pieces;
            std::vector<Eigen::Vector2d> points;
            for (const double t : {ta, 0.5 * (ta + tb), tb})
                for (const Eigen::Vector2d &p : coveringPolygon(obstacle.shape, obstacle.trajectory.poseAt(t)))
                    points.push_back(p);
            std::vector<Eigen::Vector2d> hull = convexHull(std::move(points));
            if (out.empty() || hull != out.back())
                out.push_back(std::move(hull));
        }
        return out;
    }
} // namespace lastmile
