#include "lastmile/core/GeneratedWorlds.h"

#include <cmath>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "WorldRandom.h"
#include "WorldShapes.h"

namespace lastmile
{
    using detail::addBox;
    using detail::addTurnedBox;
    using detail::distanceToLane;
    using detail::uniform;
    using detail::uniformInt;

    namespace
    {
        /** A scenario with the generated worlds' common vehicle, tolerances and name. */
        Scenario baseScenario(const std::string &prefix, std::uint64_t seed, const std::string &description)
        {
            Scenario sc;
            sc.name = prefix + "_" + std::to_string(seed);
            sc.description = description;
            sc.vehicle.maxCurvatureRate = GeneratedWorlds::MAX_CURVATURE_RATE;
            sc.goal.positionTolerance = 0.5;
            sc.goal.headingTolerance = 0.1;
            return sc;
        }
    } // namespace

    const char *toString(GeneratedWorldKind kind)
    {
        switch (kind)
        {
        case GeneratedWorldKind::ParkingAisles:
            return "parking_aisles";
        case GeneratedWorldKind::Warehouse:
            return "warehouse";
        case GeneratedWorldKind::CampusGrid:
            return "campus_grid";
        case GeneratedWorldKind::PolygonBuildings:
            return "polygon_buildings";
        }
        return "parking_aisles";
    }

    Scenario makeParkingAislesWorld(std::uint64_t seed)
    {
        using P = ParkingAislesWorld;
        Scenario sc = baseScenario("parking_aisles", seed, "An aisle between two rows of perpendicular bays");
        std::mt19937_64 rng(seed);
        const int bays = uniformInt(rng, P::MIN_BAYS, P::MAX_BAYS);
        const double bayWidth = uniform(rng, P::MIN_BAY_WIDTH, P::MAX_BAY_WIDTH);
        const double aisle = uniform(rng, P::MIN_AISLE_WIDTH, P::MAX_AISLE_WIDTH);
        const double occupancy = uniform(rng, P::MIN_OCCUPANCY, P::MAX_OCCUPANCY);
        const bool goalInBay = detail::unit(rng) < 0.5;
        const int goalRow = uniformInt(rng, 0, 1); // 0 south, 1 north
        const int goalBay = uniformInt(rng, 3, bays - 4);
        const double rowLength = bays * bayWidth;
        sc.bounds = {-P::START_RUN_UP - 3.0, -P::BAY_DEPTH - 1.0, rowLength + P::END_RUN_OUT + 4.0,
                     aisle + P::BAY_DEPTH + 1.0};
        sc.start.pose = {-P::START_RUN_UP, 0.5 * aisle, 0.0};
        if (goalInBay)
            sc.goal.pose = {(goalBay + 0.5) * bayWidth, goalRow == 1 ? aisle + 0.5 * P::BAY_DEPTH : -0.5 * P::BAY_DEPTH,
                            goalRow == 1 ? M_PI / 2.0 : -M_PI / 2.0};
        else
            sc.goal.pose = {rowLength + P::END_RUN_OUT, 0.5 * aisle, 0.0};
        for (int row = 0; row < 2; ++row)
            for (int i = 0; i < bays; ++i)
            {
                const double shift = uniform(rng, -P::CAR_JITTER, P::CAR_JITTER);
                const double yaw = M_PI / 2.0 + uniform(rng, -P::CAR_YAW_JITTER, P::CAR_YAW_JITTER);
                const bool parked = detail::unit(rng) < occupancy;
                const bool keptFree = goalInBay && row == goalRow && std::abs(i - goalBay) <= 1;
                if (!parked || keptFree)
                    continue;
                const double y = row == 1 ? aisle + 0.5 * P::BAY_DEPTH : -0.5 * P::BAY_DEPTH;
                addTurnedBox(sc, {(i + 0.5) * bayWidth + shift, y}, yaw, P::CAR_LENGTH, P::CAR_WIDTH);
            }
        return sc;
    }

    Scenario makeWarehouseWorld(std::uint64_t seed)
    {
        using W = WarehouseWorld;
        Scenario sc = baseScenario("warehouse", seed, "Parallel racks with narrow aisles and wide cross aisles");
        std::mt19937_64 rng(seed);
        const int racks = uniformInt(rng, W::MIN_RACKS, W::MAX_RACKS);
        const double depth = uniform(rng, W::MIN_RACK_DEPTH, W::MAX_RACK_DEPTH);
        const double length = uniform(rng, W::MIN_RACK_LENGTH, W::MAX_RACK_LENGTH);
        const double aisle = uniform(rng, W::MIN_AISLE_WIDTH, W::MAX_AISLE_WIDTH);
        const double cross = uniform(rng, W::MIN_CROSS_WIDTH, W::MAX_CROSS_WIDTH);
        const int goalAisle = uniformInt(rng, 0, racks - 2);
        const double rackY0 = W::FRONT_WIDTH;
        const double pitch = depth + aisle;
        sc.bounds = {0.0, 0.0, 2.0 * cross + length, rackY0 + racks * depth + (racks - 1) * aisle + W::FRONT_WIDTH};
        for (int j = 0; j < racks; ++j)
            addBox(sc, cross, rackY0 + j * pitch, cross + length, rackY0 + j * pitch + depth);
        sc.start.pose = {0.5 * cross, 0.5 * W::FRONT_WIDTH, M_PI / 2.0};
        sc.goal.pose = {cross + 0.5 * length, rackY0 + goalAisle * pitch + depth + 0.5 * aisle, 0.0};
        return sc;
    }

    Scenario makeCampusGridWorld(std::uint64_t seed)
    {
        using C = CampusGridWorld;
        Scenario sc = baseScenario("campus_grid", seed, "Blocks of buildings with roads between and around them");
        std::mt19937_64 rng(seed);
        const int nx = uniformInt(rng, C::MIN_BLOCKS_X, C::MAX_BLOCKS_X);
        const int ny = uniformInt(rng, C::MIN_BLOCKS_Y, C::MAX_BLOCKS_Y);
        const double side = uniform(rng, C::MIN_BLOCK_SIDE, C::MAX_BLOCK_SIDE);
        const double road = uniform(rng, C::MIN_ROAD_WIDTH, C::MAX_ROAD_WIDTH);
        const double pitch = side + road;
        sc.bounds = {0.0, 0.0, road + nx * pitch, road + ny * pitch};
        for (int i = 0; i < nx; ++i)
            for (int j = 0; j < ny; ++j)
            {
                const double bx = road + i * pitch, by = road + j * pitch;
                const int splitX = uniformInt(rng, 1, 2), splitY = uniformInt(rng, 1, 2);
                for (int a = 0; a < splitX; ++a)
                    for (int b = 0; b < splitY; ++b)
                    {
                        const double w = side / splitX, h = side / splitY;
                        const double setback = uniform(rng, C::MIN_SETBACK, C::MAX_SETBACK);
                        addBox(sc, bx + a * w + setback, by + b * h + setback, bx + (a + 1) * w - setback,
                               by + (b + 1) * h - setback);
                    }
            }
        sc.start.pose = {road + 0.5 * side, 0.5 * road, 0.0};
        // Road segments: horizontal ones (nx per road line, ny + 1 lines), then vertical ones.
        const int horizontal = nx * (ny + 1), vertical = ny * (nx + 1);
        int k = uniformInt(rng, 1, horizontal + vertical - 1); // 0 is the start's segment
        const bool backwards = detail::unit(rng) < 0.5;
        if (k < horizontal)
            sc.goal.pose = {road + (k % nx) * pitch + 0.5 * side, (k / nx) * pitch + 0.5 * road,
                            backwards ? M_PI : 0.0};
        else
        {
            k -= horizontal;
            sc.goal.pose = {(k % (nx + 1)) * pitch + 0.5 * road, road + (k / (nx + 1)) * pitch + 0.5 * side,
                            backwards ? -M_PI / 2.0 : M_PI / 2.0};
        }
        return sc;
    }

    Scenario makePolygonBuildingsWorld(std::uint64_t seed)
    {
        using B = PolygonBuildingsWorld;
        Scenario sc = baseScenario("polygon_buildings", seed, "Convex and concave polygon buildings on open ground");
        std::mt19937_64 rng(seed);
        sc.bounds = {0.0, 0.0, B::WIDTH, B::HEIGHT};
        sc.start.pose = {B::START_X, uniform(rng, B::MIN_END_Y, B::MAX_END_Y), 0.0};
        sc.goal.pose = {B::GOAL_X, uniform(rng, B::MIN_END_Y, B::MAX_END_Y), 0.0};
        const int target = uniformInt(rng, B::MIN_BUILDINGS, B::MAX_BUILDINGS);

        const double carRadius = 0.5 * std::hypot(sc.vehicle.length, sc.vehicle.width);
        const Eigen::Vector2d ends[] = {{sc.start.pose.x, sc.start.pose.y}, {sc.goal.pose.x, sc.goal.pose.y}};
        const Eigen::Vector2d laneDir[] = {{1.0, 0.0}, {-1.0, 0.0}}; // out of the start, back from the goal
        const double laneHalfWidth = 0.5 * sc.vehicle.width + B::CLEARANCE_MARGIN;
        std::vector<std::pair<Eigen::Vector2d, double>> placed; // circumcircles
        for (int draw = 0; draw < B::MAX_DRAWS && static_cast<int>(placed.size()) < target; ++draw)
        {
            const Eigen::Vector2d c(uniform(rng, B::BUILDING_XMIN, B::BUILDING_XMAX), uniform(rng, 0.0, B::HEIGHT));
            const double r = uniform(rng, B::MIN_RADIUS, B::MAX_RADIUS);
            const int n = uniformInt(rng, B::MIN_VERTICES, B::MAX_VERTICES);
            const bool concave = detail::unit(rng) < 0.5;
            const double turn = uniform(rng, 0.0, 2.0 * M_PI);
            PolygonObstacle p;
            for (int k = 0; k < n; ++k)
            {
                // Angles strictly increase within one turn (jitter below half a step), so the ring is simple.
                const double angle = turn + 2.0 * M_PI * (k + uniform(rng, -0.35, 0.35)) / n;
                const double radius = concave ? r * uniform(rng, B::CONCAVE_MIN_FRACTION, 1.0) : r;
                p.vertices.emplace_back(c + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
            }
            bool clear = c.y() - r > sc.bounds.ymin && c.y() + r < sc.bounds.ymax;
            for (const auto &[oc, orad] : placed)
                clear = clear && (c - oc).norm() > r + orad + B::MIN_GAP;
            for (int i = 0; i < 2; ++i)
                clear = clear && (c - ends[i]).norm() > carRadius + B::CLEARANCE_MARGIN + r &&
                        distanceToLane(c, ends[i], laneDir[i], B::LEAD_LENGTH) > laneHalfWidth + r;
            if (!clear)
                continue;
            placed.emplace_back(c, r);
            sc.staticObstacles.emplace_back(std::in_place_type<PolygonObstacle>, std::move(p));
        }
        return sc;
    }

    Scenario makeGeneratedWorld(GeneratedWorldKind kind, std::uint64_t seed)
    {
        switch (kind)
        {
        case GeneratedWorldKind::ParkingAisles:
            return makeParkingAislesWorld(seed);
        case GeneratedWorldKind::Warehouse:
            return makeWarehouseWorld(seed);
        case GeneratedWorldKind::CampusGrid:
            return makeCampusGridWorld(seed);
        case GeneratedWorldKind::PolygonBuildings:
            return makePolygonBuildingsWorld(seed);
        }
        return makeParkingAislesWorld(seed);
    }
} // namespace lastmile
