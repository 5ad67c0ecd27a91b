#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "lastmile/core/Scenario.h"

namespace lastmile
{
    /**
     * \brief Seeded generators of structured worlds: parking aisles, a warehouse, a campus grid and
     * polygon buildings. Same kind and seed, same world on every platform (std::mt19937_64 mapped to
     * [0, 1) by its top 53 bits, as makeDiskWorld()). Every world uses the default vehicle
     * (VehicleParams{}, 4 m x 1.8 m, max_curvature 0.25) with max_curvature_rate MAX_CURVATURE_RATE,
     * forward driving only, goal tolerances 0.5 m and 0.1 rad. Obstacles are polygons (simple,
     * counter-clockwise, closed implicitly: the last vertex joins the first, none is repeated).
     * Start and goal footprints are free of every obstacle and inside the bounds by construction;
     * the layouts keep turning room for a car of this turning radius, which makes the worlds
     * solvable in practice but is not a proof for every seed.
     */
    struct GeneratedWorlds
    {
        /** \brief The vehicle's curvature-rate limit in every generated world, 1/m^2. */
        static constexpr double MAX_CURVATURE_RATE = 0.15;
    };

    /**
     * \brief Parking aisles: one straight aisle along x (width uniform in [MIN_AISLE_WIDTH,
     * MAX_AISLE_WIDTH]) between two rows of perpendicular bays (count per row uniform in [MIN_BAYS,
     * MAX_BAYS], width uniform in [MIN_BAY_WIDTH, MAX_BAY_WIDTH], depth BAY_DEPTH). A bay holds a parked
     * car (a CAR_LENGTH x CAR_WIDTH rectangle shifted up to CAR_JITTER across the bay and turned up to
     * CAR_YAW_JITTER) with a probability uniform in [MIN_OCCUPANCY, MAX_OCCUPANCY] per world. The start
     * is in the aisle, START_RUN_UP before the first bay, heading along it. The goal is, with probability
     * 1/2, a free bay (nose-in, its two neighbours free too, at least 3 bays from either end of the
     * row), else the far end of the aisle (END_RUN_OUT past the last bay, heading along the aisle).
     */
    struct ParkingAislesWorld
    {
        static constexpr int MIN_BAYS = 8;
        static constexpr int MAX_BAYS = 14;
        static constexpr double MIN_BAY_WIDTH = 2.6;
        static constexpr double MAX_BAY_WIDTH = 3.0;
        static constexpr double BAY_DEPTH = 5.0;
        static constexpr double MIN_AISLE_WIDTH = 7.0;
        static constexpr double MAX_AISLE_WIDTH = 8.0;
        static constexpr double MIN_OCCUPANCY = 0.6;
        static constexpr double MAX_OCCUPANCY = 0.9;
        static constexpr double CAR_LENGTH = 4.4;
        static constexpr double CAR_WIDTH = 1.8;
        static constexpr double CAR_JITTER = 0.15;            ///< m, across the bay
        static constexpr double CAR_YAW_JITTER = M_PI / 60.0; ///< rad (3 deg)
        static constexpr double START_RUN_UP = 6.0;           ///< m, start centre before the first bay
        static constexpr double END_RUN_OUT = 4.0;            ///< m, far-end goal centre past the last bay
    };

    /**
     * \brief Warehouse: parallel racks along x (count uniform in [MIN_RACKS, MAX_RACKS], depth uniform
     * in [MIN_RACK_DEPTH, MAX_RACK_DEPTH], length uniform in [MIN_RACK_LENGTH, MAX_RACK_LENGTH]) with
     * narrow aisles between them (width uniform in [MIN_AISLE_WIDTH, MAX_AISLE_WIDTH]), and wide cross
     * aisles at both ends of the racks (width uniform in [MIN_CROSS_WIDTH, MAX_CROSS_WIDTH]) and below and
     * above them (FRONT_WIDTH). The bounds are the walls. The start is in the west cross aisle heading
     * north; the goal is in the middle of one narrow aisle (uniform), heading east.
     */
    struct WarehouseWorld
    {
        static constexpr int MIN_RACKS = 4;
        static constexpr int MAX_RACKS = 6;
        static constexpr double MIN_RACK_DEPTH = 1.2;
        static constexpr double MAX_RACK_DEPTH = 2.4;
        static constexpr double MIN_RACK_LENGTH = 20.0;
        static constexpr double MAX_RACK_LENGTH = 30.0;
        static constexpr double MIN_AISLE_WIDTH = 3.2;
        static constexpr double MAX_AISLE_WIDTH = 4.0;
        static constexpr double MIN_CROSS_WIDTH = 10.0;
        static constexpr double MAX_CROSS_WIDTH = 12.0;
        static constexpr double FRONT_WIDTH = 7.0;
    };

    /**
     * \brief Campus grid: a grid of blocks (MIN_BLOCKS_X..MAX_BLOCKS_X by MIN_BLOCKS_Y..MAX_BLOCKS_Y,
     * block sides uniform in [MIN_BLOCK_SIDE, MAX_BLOCK_SIDE]) with roads of width uniform in
     * [MIN_ROAD_WIDTH, MAX_ROAD_WIDTH] between and around them. Each block is split into 1 or 2 parts
     * along each side, each part a rectangular building set back uniform in [MIN_SETBACK, MAX_SETBACK]
     * from its part's edges. Start and goal are mid-block on road centre lines: the start on the
     * bottom road at the first block heading east, the goal on another road segment (uniform), heading
     * either way along it.
     */
    struct CampusGridWorld
    {
        static constexpr int MIN_BLOCKS_X = 3;
        static constexpr int MAX_BLOCKS_X = 4;
        static constexpr int MIN_BLOCKS_Y = 2;
        static constexpr int MAX_BLOCKS_Y = 3;
        static constexpr double MIN_BLOCK_SIDE = 14.0;
        static constexpr double MAX_BLOCK_SIDE = 22.0;
        static constexpr double MIN_ROAD_WIDTH = 9.0;
        static constexpr double MAX_ROAD_WIDTH = 11.0;
        static constexpr double MIN_SETBACK = 0.5;
        static constexpr double MAX_SETBACK = 2.0;
    };

    /**
     * \brief Polygon buildings: WIDTH x HEIGHT open ground with up to MAX_BUILDINGS (target count uniform
     * in [MIN_BUILDINGS, MAX_BUILDINGS]) polygon buildings, each convex or concave with probability 1/2:
     * vertex count uniform in [MIN_VERTICES, MAX_VERTICES] at jittered angles around a centre uniform in
     * the middle band (x in [BUILDING_XMIN, BUILDING_XMAX]), circumradius uniform in [MIN_RADIUS,
     * MAX_RADIUS]; a convex building has every vertex on the circle, a concave one radii uniform in
     * [CONCAVE_MIN_FRACTION, 1] of it (star-shaped about its centre, so simple). A building is redrawn
     * when its circumcircle comes within MIN_GAP of another's, within CLEARANCE_MARGIN of the circle
     * circumscribing the car at the start or goal, or of the lead lanes (LEAD_LENGTH out of the start and
     * into the goal along their headings, as makeDiskWorld() keeps them). Start (START_X, y0, 0) and goal
     * (GOAL_X, y1, 0) with y0, y1 uniform in [MIN_END_Y, MAX_END_Y]. At most MAX_DRAWS draws per world.
     */
    struct PolygonBuildingsWorld
    {
        static constexpr double WIDTH = 60.0;
        static constexpr double HEIGHT = 40.0;
        static constexpr int MIN_BUILDINGS = 8;
        static constexpr int MAX_BUILDINGS = 14;
        static constexpr int MIN_VERTICES = 4;
        static constexpr int MAX_VERTICES = 9;
        static constexpr double MIN_RADIUS = 2.5;
        static constexpr double MAX_RADIUS = 5.5;
        static constexpr double CONCAVE_MIN_FRACTION = 0.45;
        static constexpr double BUILDING_XMIN = 10.0;
        static constexpr double BUILDING_XMAX = 50.0;
        static constexpr double MIN_GAP = 4.0;
        static constexpr double CLEARANCE_MARGIN = 0.5;
        static constexpr double LEAD_LENGTH = 6.0;
        static constexpr double START_X = 4.0;
        static constexpr double GOAL_X = 56.0;
        static constexpr double MIN_END_Y = 8.0;
        static constexpr double MAX_END_Y = 32.0;
        static constexpr int MAX_DRAWS = 2000;
    };

    /** \brief The kinds of generated world. */
    enum class GeneratedWorldKind
    {
        ParkingAisles,
        Warehouse,
        CampusGrid,
        PolygonBuildings,
    };

    /** \brief "parking_aisles", "warehouse", "campus_grid", "polygon_buildings" (the worlds' name prefixes). */
    const char *toString(GeneratedWorldKind kind);

    /** \brief One parking-aisles world, named "parking_aisles_<seed>". */
    Scenario makeParkingAislesWorld(std::uint64_t seed);
    /** \brief One warehouse world, named "warehouse_<seed>". */
    Scenario makeWarehouseWorld(std::uint64_t seed);
    /** \brief One campus-grid world, named "campus_grid_<seed>". */
    Scenario makeCampusGridWorld(std::uint64_t seed);
    /** \brief One polygon-buildings world, named "polygon_buildings_<seed>". */
    Scenario makePolygonBuildingsWorld(std::uint64_t seed);
    /** \brief The generator of \e kind for \e seed. */
    Scenario makeGeneratedWorld(GeneratedWorldKind kind, std::uint64_t seed);
} // namespace lastmile
