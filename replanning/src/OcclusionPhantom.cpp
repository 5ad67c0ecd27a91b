#include "lastmile/replanning/OcclusionPhantom.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "lastmile/core/Geometry2D.h"

namespace lastmile::replanning
{
    bool lineOfSightBlocked(const std::vector<StaticObstacle> &occluders, const Eigen::Vector2d &sensor,
                            const Eigen::Vector2d &target)
    {
        for (const StaticObstacle &s : occluders)
        {
            if (const auto *disk = std::get_if<DiskObstacle>(&s))
            {
                if (pointSegmentDistance(disk->centre, sensor, target) < disk->radius)
                    return true;
            }
            else if (const auto *poly = std::get_if<PolygonObstacle>(&s))
            {
                const PolygonView view(poly->vertices);
                for (std::size_t i = 0; i < view.size(); ++i)
                    if (segmentsIntersect(sensor, target, view[i], view.next(i)))
                        return true;
            }
        }
        return false;
    }

    std::optional<MovingObstacle> occlusionPhantom(const std::vector<CurveSegment> &path, double fromS, double t,
                                                   const Eigen::Vector2d &sensor, const Scenario &scenario,
                                                   const PhantomParams &params)
    {
        if (path.empty())
            return std::nullopt;
        const double end = path.back().end().s;
        double hidden = -1.0;
        for (double s = fromS + params.step; s <= end + 1e-9; s += params.step)
        {
            const Pose2 p = pathStateAt(path, s).pose;
            if (lineOfSightBlocked(scenario.staticObstacles, sensor, Eigen::Vector2d(p.x, p.y)))
            {
                hidden = s;
                break;
            }
        }
        if (hidden < 0.0)
            return std::nullopt;

        MovingObstacle phantom;
        phantom.id = "phantom";
        phantom.shape.type = ObstacleShape::Type::Box;
        phantom.shape.length = params.length;
        phantom.shape.width = params.width;
        std::vector<Waypoint> waypoints;
        double time = t;
        Eigen::Vector2d last = Eigen::Vector2d::Zero();
        for (double s = hidden;; s = std::max(s - params.step, fromS))
        {
            const Pose2 p = pathStateAt(path, s).pose;
            const double heading = normalizeAngle(p.theta + M_PI);
            // Its right is the path's left: keep there as far as the free space allows.
            const Eigen::Vector2d left(-std::sin(p.theta), std::cos(p.theta));
            // The shift grows in 0.5 m steps while the box stays clear: it never jumps across a wall.
            const Eigen::Vector2d onPath(p.x, p.y);
            Eigen::Vector2d at = onPath;
            for (double d = 0.5; d <= params.maxShift + 1e-9; d += 0.5)
            {
                const Eigen::Vector2d c = onPath + d * left;
                const RectangleCorners r = orientedRectangle({c.x(), c.y(), heading}, params.length, params.width);
                const bool clear = rectangleInsideBounds(r, scenario.bounds) &&
                                   rectangleStaticClearance(r, scenario, params.margin) >= params.margin;
                if (clear)
                    at = c;
                else if (at != onPath || d >= 1.0)
                    break;
            }
            if (!waypoints.empty())
                time += std::max((at - last).norm(), 1e-3) / params.speed;
            waypoints.push_back({time, {at.x(), at.y(), heading}});
            last = at;
            if (s <= fromS)
                break;
        }
        phantom.trajectory = ScriptedTrajectory(std::move(waypoints));
        return phantom;
    }
} // namespace lastmile::replanning
