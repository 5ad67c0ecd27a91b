#include "lastmile/core/DiskWorld.h"

#include <cmath>
#include <random>
#include <string>
#include <utility>

#include "WorldRandom.h"

namespace lastmile
{
    using detail::distanceToLane;
    using detail::uniform;

    Scenario makeDiskWorld(std::uint64_t seed, double startHeading)
    {
        Scenario sc;
        sc.name = "disk_world_" + std::to_string(seed);
        sc.description = "The paper's random world: 15 disks of radius in [0.5, 2] between start and goal";
        sc.bounds = {DiskWorld::BOUNDS_MIN, DiskWorld::BOUNDS_MIN, DiskWorld::BOUNDS_MAX, DiskWorld::BOUNDS_MAX};
        sc.vehicle.maxCurvatureRate = DiskWorld::MAX_CURVATURE_RATE;
        sc.start.pose = {0.0, 0.0, normalizeAngle(startHeading)};
        sc.goal.pose = {DiskWorld::GOAL_X, DiskWorld::GOAL_Y, DiskWorld::GOAL_HEADING};

        const double carRadius = 0.5 * std::hypot(sc.vehicle.length, sc.vehicle.width);
        const Eigen::Vector2d keepClear[] = {{sc.start.pose.x, sc.start.pose.y}, {sc.goal.pose.x, sc.goal.pose.y}};
        // Lead lanes: ahead of the start, and behind the goal (the car arrives along the goal heading).
        const Eigen::Vector2d laneDir[] = {{std::cos(sc.start.pose.theta), std::sin(sc.start.pose.theta)},
                                           {-std::cos(sc.goal.pose.theta), -std::sin(sc.goal.pose.theta)}};
        const double laneHalfWidth = 0.5 * sc.vehicle.width + DiskWorld::CLEARANCE_MARGIN;
        std::mt19937_64 rng(seed);
        while (static_cast<int>(sc.staticObstacles.size()) < DiskWorld::DISK_COUNT)
        {
            DiskObstacle d;
            d.centre.x() = uniform(rng, DiskWorld::CENTRE_MIN, DiskWorld::CENTRE_MAX);
            d.centre.y() = uniform(rng, DiskWorld::CENTRE_MIN, DiskWorld::CENTRE_MAX);
            d.radius = uniform(rng, DiskWorld::MIN_RADIUS, DiskWorld::MAX_RADIUS);
            bool clear = true;
            for (int i = 0; i < 2; ++i)
                clear = clear &&
                        (d.centre - keepClear[i]).norm() > carRadius + DiskWorld::CLEARANCE_MARGIN + d.radius &&
                        distanceToLane(d.centre, keepClear[i], laneDir[i], DiskWorld::LEAD_LENGTH) >
                            laneHalfWidth + d.radius;
            if (clear)
                sc.staticObstacles.emplace_back(std::in_place_type<DiskObstacle>, d);
        }
        return sc;
    }
} // namespace lastmile
