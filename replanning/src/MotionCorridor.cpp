#include "lastmile/replanning/MotionCorridor.h"

#include <algorithm>
#include <cmath>
#include <variant>

#include "lastmile/core/Footprint.h"
#include "lastmile/core/Geometry2D.h"

namespace lastmile::replanning
{
    void appendFootprintObstacle(std::vector<StaticObstacle> &out, const ObstacleShape &shape, const Pose2 &pose,
                                 double grow, double growEnds)
    {
        // Built in place: GCC 12 reports a false "maybe-uninitialized" for a moved-in variant temporary.
        if (shape.type == ObstacleShape::Type::Disk)
        {
            auto &disk = std::get<DiskObstacle>(out.emplace_back(std::in_place_type<DiskObstacle>));
            disk.centre = Eigen::Vector2d(pose.x, pose.y);
            disk.radius = shape.radius + grow;
        }
        else
        {
            const RectangleCorners c =
                orientedRectangle(pose, shape.length + 2 * (grow + growEnds), shape.width + 2 * grow);
            auto &poly = std::get<PolygonObstacle>(out.emplace_back(std::in_place_type<PolygonObstacle>));
            poly.vertices.assign(c.begin(), c.end());
        }
    }

    double earliestArrival(double distance, double v0, double accel, double vmax)
    {
        if (distance <= 0.0)
            return 0.0;
        v0 = std::clamp(v0, 0.0, vmax);
        if (accel <= 0.0)
            return v0 > 0.0 ? distance / v0 : HUGE_VAL;
        const double t1 = (vmax - v0) / accel;
        const double s1 = v0 * t1 + 0.5 * accel * t1 * t1;
        if (distance <= s1)
            return (-v0 + std::sqrt(v0 * v0 + 2.0 * accel * distance)) / accel;
        return t1 + (distance - s1) / vmax;
    }

    namespace
    {
        /** Half the diagonal of the shape (its bounding radius about the centre). */
        double boundingRadius(const ObstacleShape &s)
        {
            return s.type == ObstacleShape::Type::Disk ? s.radius : 0.5 * std::hypot(s.length, s.width);
        }

        /** How far the timing's covering circles reach beyond the shape's sides, m. */
        double circleOverhang(const ObstacleShape &s)
        {
            if (s.type == ObstacleShape::Type::Disk)
                return 0.0;
            return CircleFootprint::circleRadius(s.length, s.width) - 0.5 * s.width;
        }

        bool footprintHits(const ObstacleShape &shape, const Pose2 &pose, double grow, const RectangleCorners &r)
        {
            if (shape.type == ObstacleShape::Type::Disk)
                return rectangleIntersectsDisk(r, Eigen::Vector2d(pose.x, pose.y), shape.radius + grow);
            return rectanglesIntersect(r, orientedRectangle(pose, shape.length + 2 * grow, shape.width + 2 * grow));
        }
    } // namespace

    std::vector<StaticObstacle> motionCorridor(const timing::ObstacleList &moving, const CarState &car,
                                               const Scenario &scenario, const CorridorParams &params)
    {
        std::vector<StaticObstacle> out;
        const VehicleParams &veh = scenario.vehicle;
        ObstacleShape egoShape;
        egoShape.type = ObstacleShape::Type::Box;
        egoShape.length = veh.length;
        egoShape.width = veh.width;
        const double egoOverhang = circleOverhang(egoShape);
        const double egoRadius = boundingRadius(egoShape);
        // The ego's own footprint and the goal's stay free, a little grown so the planner's start and
        // goal are not in contact with the corridor.
        const RectangleCorners egoNow = orientedRectangle(car.pose, veh.length + 0.2, veh.width + 0.2);
        const RectangleCorners atGoal = orientedRectangle(scenario.goal.pose, veh.length + 0.2, veh.width + 0.2);
        const Eigen::Vector2d egoAt(car.pose.x, car.pose.y);

        for (const auto &p : moving)
        {
            const ObstacleShape &shape = p->shape();
            const double baseGrow = circleOverhang(shape) + egoOverhang + params.margin;
            // Sample so that consecutive footprints overlap by half their smallest extent.
            const Pose2 a = p->poseAt(car.t), b = p->poseAt(car.t + 1.0);
            const double speed = std::hypot(b.x - a.x, b.y - a.y);
            const double extent =
                (shape.type == ObstacleShape::Type::Disk ? 2.0 * shape.radius : std::min(shape.length, shape.width)) +
                2.0 * (baseGrow + params.uncertaintyScale * p->uncertaintyRadius(car.t));
            const double step = std::clamp(0.5 * extent / std::max(speed, 1e-6), 0.05, 0.5);
            const int samples = static_cast<int>(std::ceil(params.horizon / step));
            for (int k = 0; k <= samples; ++k)
            {
                const double tau = std::min(k * step, params.horizon);
                const double t = car.t + tau;
                const Pose2 pose = p->poseAt(t);
                const double grow = baseGrow + params.uncertaintyScale * p->uncertaintyRadius(t);
                const double gap =
                    (Eigen::Vector2d(pose.x, pose.y) - egoAt).norm() - egoRadius - (boundingRadius(shape) + grow);
                // Either way: the ego may be reversing, or may reverse.
                const double early = earliestArrival(gap, std::abs(car.v), veh.maxAccel, veh.topSpeed()) - params.slack;
                const double late = std::max(gap, 0.0) / params.slowSpeed + params.slack;
                if (tau < early || tau > late)
                    continue; // the ego cannot be there then, or will have long passed
                if (footprintHits(shape, pose, grow, egoNow) || footprintHits(shape, pose, grow, atGoal))
                    continue;
                appendFootprintObstacle(out, shape, pose, grow);
            }
        }
        return out;
    }
} // namespace lastmile::replanning
