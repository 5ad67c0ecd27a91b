#include "lastmile/timing/ScriptedObstaclePrediction.h"

#include <cmath>
#include <stdexcept>

namespace lastmile::timing
{
    namespace
    {
        void validateShape(const ObstacleShape &s)
        {
            const bool ok = s.type == ObstacleShape::Type::Disk ? (s.radius > 0.0 && std::isfinite(s.radius))
                                                                : (s.length > 0.0 && s.width > 0.0 &&
                                                                   std::isfinite(s.length) && std::isfinite(s.width));
            if (!ok)
                throw std::invalid_argument("obstacle shape: sizes must be positive and finite");
        }
    } // namespace

    ScriptedObstaclePrediction::ScriptedObstaclePrediction(MovingObstacle obstacle) : obstacle_(std::move(obstacle))
    {
        if (obstacle_.trajectory.empty())
            throw std::invalid_argument("scripted obstacle '" + obstacle_.id + "': empty trajectory");
        validateShape(obstacle_.shape);
        for (const Waypoint &w : obstacle_.trajectory.waypoints())
            if (!std::isfinite(w.t) || !isFinite(w.pose))
                throw std::invalid_argument("scripted obstacle '" + obstacle_.id + "': non-finite waypoint");
    }

    std::vector<MotionSegment> ScriptedObstaclePrediction::segments(double ta, double tb) const
    {
        std::vector<MotionSegment> out;
        const auto &w = obstacle_.trajectory.waypoints();
        double cursor = ta;
        // Stationary before the first waypoint.
        if (cursor < w.front().t)
        {
            const double end = std::min(tb, w.front().t);
            out.push_back({cursor, end, w.front().pose, w.front().pose});
            cursor = end;
        }
        for (std::size_t k = 0; k + 1 < w.size() && cursor < tb; ++k)
        {
            if (w[k + 1].t <= cursor)
                continue;
            const double a = std::max(cursor, w[k].t);
            const double b = std::min(tb, w[k + 1].t);
            if (b > a)
                out.push_back({a, b, obstacle_.trajectory.poseAt(a), obstacle_.trajectory.poseAt(b)});
            cursor = b;
        }
        if (cursor < tb)
            out.push_back({cursor, tb, w.back().pose, w.back().pose});
        return out;
    }

    ScriptedObstaclePrediction ScriptedObstaclePrediction::shifted(double tau) const
    {
        MovingObstacle copy = obstacle_;
        std::vector<Waypoint> w = copy.trajectory.waypoints();
        for (Waypoint &p : w)
            p.t += tau;
        copy.trajectory = ScriptedTrajectory(std::move(w));
        return ScriptedObstaclePrediction(std::move(copy));
    }
} // namespace lastmile::timing
