#pragma once

// Shared fixtures of the timing tests: seeded random instances and exact-geometry oracles
// (rectangle vs disk / rectangle), written independently of the library's circle covers.

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/core/PathNode.h"
#include "lastmile/core/VehicleParams.h"
#include "lastmile/timing/ConstantVelocityPrediction.h"
#include "lastmile/timing/ObstaclePrediction.h"
#include "lastmile/timing/PathGeometry.h"
#include "lastmile/timing/ScriptedObstaclePrediction.h"
#include "lastmile/timing/SegmentMotion.h"
#include "lastmile/timing/TimingResult.h"

namespace lastmile::timing::test
{
    inline VehicleParams testVehicle()
    {
        VehicleParams v;
        v.length = 4.0;
        v.width = 1.8;
        v.maxSpeed = 3.0;
        v.maxAccel = 1.0;
        v.maxCurvature = 0.25;
        return v;
    }

    /** A gently curving path of n nodes, segments of 0.8..1.4 m (shorter than the car). */
    inline GeometricPath randomPath(std::mt19937 &rng, int n)
    {
        std::uniform_real_distribution<double> len(0.8, 1.4), turn(-0.15, 0.15);
        GeometricPath path;
        PathNode node;
        path.push_back(node);
        for (int i = 1; i < n; ++i)
        {
            const double ds = len(rng), dth = turn(rng);
            PathNode next;
            const double mid = node.pose.theta + 0.5 * dth;
            next.pose = {node.pose.x + ds * std::cos(mid), node.pose.y + ds * std::sin(mid), node.pose.theta + dth};
            next.s = node.s + ds;
            next.kappa = dth / ds;
            path.push_back(next);
            node = next;
        }
        return path;
    }

    inline GeometricPath straightPath(int n, double spacing)
    {
        GeometricPath path;
        for (int i = 0; i < n; ++i)
        {
            PathNode p;
            p.pose = {i * spacing, 0.0, 0.0};
            p.s = i * spacing;
            path.push_back(p);
        }
        return path;
    }

    inline MovingObstacle makeObstacle(const ObstacleShape &shape, const std::vector<Waypoint> &waypoints)
    {
        MovingObstacle o;
        o.id = "o";
        o.shape = shape;
        o.trajectory = ScriptedTrajectory(waypoints);
        return o;
    }

    /** An obstacle crossing the path perpendicularly at node \e k at time \e tc with speed \e speed. */
    inline std::shared_ptr<ScriptedObstaclePrediction> crossingObstacle(const GeometricPath &path, int k, double tc,
                                                                        double speed, const ObstacleShape &shape)
    {
        const Pose2 &p = path[static_cast<std::size_t>(k)].pose;
        const Eigen::Vector2d n(-std::sin(p.theta), std::cos(p.theta));
        const double reach = 12.0;
        const Eigen::Vector2d a = Eigen::Vector2d(p.x, p.y) - reach * n, b = Eigen::Vector2d(p.x, p.y) + reach * n;
        const double heading = std::atan2(n.y(), n.x());
        const double t0 = tc - reach / speed, t1 = tc + reach / speed;
        return std::make_shared<ScriptedObstaclePrediction>(
            makeObstacle(shape, {{t0, {a.x(), a.y(), heading}}, {t1, {b.x(), b.y(), heading}}}));
    }

    /**
     * \e count random obstacles crossing \e path at nodes from \e firstNode (at most n - 2) to n - 2 at
     * times in [tcMin, tcMax]: 60 % disks, 25 % boxes, 15 % tracked pedestrians with growing uncertainty.
     */
    inline ObstacleList randomCrossings(std::mt19937 &rng, const GeometricPath &path, int count, int firstNode = 6,
                                        double tcMin = 2.0, double tcMax = 9.0)
    {
        ObstacleList list;
        std::uniform_int_distribution<int> node(std::min(firstNode, static_cast<int>(path.size()) - 2),
                                                static_cast<int>(path.size()) - 2);
        std::uniform_real_distribution<double> tc(tcMin, tcMax), speed(0.8, 2.0), r(0.3, 0.8), pick(0.0, 1.0);
        for (int k = 0; k < count; ++k)
        {
            const int at = node(rng);
            const double p = pick(rng);
            if (p < 0.6)
                list.push_back(crossingObstacle(path, at, tc(rng), speed(rng), ObstacleShape::disk(r(rng))));
            else if (p < 0.85)
                list.push_back(crossingObstacle(path, at, tc(rng), speed(rng), ObstacleShape::box(4.0, 1.8)));
            else
            {
                // A tracked pedestrian heading for the path with growing uncertainty.
                const Pose2 &q = path[static_cast<std::size_t>(at)].pose;
                const double t = tc(rng), v = speed(rng);
                const Eigen::Vector2d n(-std::sin(q.theta), std::cos(q.theta));
                const Pose2 start{q.x - n.x() * v * t, q.y - n.y() * v * t, 0.0};
                list.push_back(std::make_shared<ConstantVelocityPrediction>(ObstacleShape::disk(0.3), 0.0, start, v * n,
                                                                            0.05, 0.05, 2.0));
            }
        }
        return list;
    }

    /** Exact: does the car rectangle at \e pose overlap the closed disk (centre, r)? */
    inline bool rectangleMeetsDisk(const Pose2 &pose, double length, double width, const Eigen::Vector2d &centre,
                                   double r)
    {
        const double c = std::cos(pose.theta), s = std::sin(pose.theta);
        const double dx = centre.x() - pose.x, dy = centre.y() - pose.y;
        const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
        const double qx = std::clamp(lx, -0.5 * length, 0.5 * length);
        const double qy = std::clamp(ly, -0.5 * width, 0.5 * width);
        return std::hypot(lx - qx, ly - qy) <= r;
    }

    /** Exact separating-axis test of two oriented rectangles (touching counts as overlap). */
    inline bool rectanglesOverlap(const Pose2 &a, double la, double wa, const Pose2 &b, double lb, double wb)
    {
        const Eigen::Vector2d ca(a.x, a.y), cb(b.x, b.y);
        const Eigen::Vector2d ua(std::cos(a.theta), std::sin(a.theta)), na(-ua.y(), ua.x());
        const Eigen::Vector2d ub(std::cos(b.theta), std::sin(b.theta)), nb(-ub.y(), ub.x());
        const Eigen::Vector2d d = cb - ca;
        for (const Eigen::Vector2d &axis : {ua, na, ub, nb})
        {
            const double ra = 0.5 * la * std::abs(ua.dot(axis)) + 0.5 * wa * std::abs(na.dot(axis));
            const double rb = 0.5 * lb * std::abs(ub.dot(axis)) + 0.5 * wb * std::abs(nb.dot(axis));
            if (std::abs(d.dot(axis)) > ra + rb)
                return false;
        }
        return true;
    }

    /** Exact: does the car at \e pose meet the obstacle's true shape at time t (plus extra radius)? */
    inline bool carMeetsObstacle(const Pose2 &pose, const VehicleParams &car, const ObstaclePrediction &o, double t)
    {
        const Pose2 op = o.poseAt(t);
        const double extra = o.uncertaintyRadius(t);
        const ObstacleShape &s = o.shape();
        if (s.type == ObstacleShape::Type::Disk)
            return rectangleMeetsDisk(pose, car.length, car.width, {op.x, op.y}, s.radius + extra);
        if (extra > 0.0) // a dilated box: conservatively its bounding disk
            return rectangleMeetsDisk(pose, car.length, car.width, {op.x, op.y},
                                      0.5 * std::hypot(s.length, s.width) + extra);
        return rectanglesOverlap(pose, car.length, car.width, op, s.length, s.width);
    }

    /** Pose of the timed motion at time \e time (SegmentMotion between nodes, \e geometry for poses). */
    template <typename Geometry>
    Pose2 poseAtTime(const GeometricPath &path, const Geometry &geometry, const std::vector<double> &t,
                     const std::vector<double> &v, double time)
    {
        std::size_t i = 0;
        while (i + 2 < t.size() && time > t[i + 1])
            ++i;
        const SegmentMotion m{path[i + 1].s - path[i].s, t[i + 1] - t[i], v[i], v[i + 1]};
        return geometry(path[i].s + m.distanceAt(std::clamp(time - t[i], 0.0, m.dt))).pose;
    }

    /** A collision found by firstCollision(): the time and the obstacle's index. */
    struct TimedCollision
    {
        double time{0.0};
        std::size_t obstacle{0};
    };

    /**
     * Dense simulation of a timing every \e step seconds from its start time to the arrival (standing at
     * node 0 until timestamps[0], the departure; the linear path geometry), the exact rectangle against
     * every obstacle: the first collision, or none.
     */
    inline std::optional<TimedCollision> firstCollision(const GeometricPath &path, const TimingResult &res,
                                                        const ObstacleList &obstacles, const VehicleParams &car,
                                                        double step)
    {
        const PathGeometry g = linearPathGeometry(path);
        for (double time = res.startTime; time <= res.timestamps.back() + 1e-12; time += step)
        {
            const Pose2 pose = poseAtTime(path, g, res.timestamps, res.speeds, time);
            for (std::size_t k = 0; k < obstacles.size(); ++k)
                if (carMeetsObstacle(pose, car, *obstacles[k], time))
                    return TimedCollision{time, k};
        }
        return std::nullopt;
    }
} // namespace lastmile::timing::test
