#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/Scenario.h"

namespace lastmile
{
    /** \brief The street layouts of generated traffic scenarios. */
    enum class TrafficLayout
    {
        StraightRoad,   ///< a two-lane road with sidewalks
        Junction,       ///< two two-lane roads crossing between four building blocks; the ego goes on or turns
        OneLanePassage, ///< a two-lane road narrowed to one lane between buildings
        ParkingAisle,   ///< a two-way aisle between rows of bays with parked cars
        OpenPlaza,      ///< an open square with planters
    };

    /** \brief Number of TrafficLayout values. */
    constexpr int TRAFFIC_LAYOUT_COUNT = 5;

    /** \brief "straight_road", "junction", "one_lane_passage", "parking_aisle", "open_plaza". */
    const char *toString(TrafficLayout layout);

    /**
     * \brief The constants of generated traffic. Movers are cars (4.5 m x 1.9 m boxes) and pedestrians
     * (disks of radius 0.3-0.4 m); each scenario has MIN_MOVERS..MAX_MOVERS of them.
     */
    struct GeneratedTraffic
    {
        static constexpr int MIN_MOVERS = 1;
        static constexpr int MAX_MOVERS = 8;
        static constexpr double CAR_LENGTH = 4.5;
        static constexpr double CAR_WIDTH = 1.9;
        /** Distance a mover keeps from the ego's start footprint at all times, and from the route's
            corridor once it is clear, m. */
        static constexpr double CLEAR_MARGIN = 0.3;
        /** The time limit: the time the route is clear, plus the route driven at this fraction of
            max_speed, plus TIME_SLACK. */
        static constexpr double ROUTE_SPEED_FRACTION = 0.5;
        static constexpr double TIME_SLACK = 20.0; ///< s
    };

    /**
     * \brief The way through a generated scenario that makes it solvable: a polyline from the start
     * to the goal that the car can follow within \e halfWidth (turns are at least 6 m in radius), and
     * the time from which no mover comes within \e halfWidth + CLEAR_MARGIN of it. No mover ever
     * comes within CLEAR_MARGIN of the start footprint, so waiting at the start until \e clearFrom
     * and then following the route is a collision-free way to the goal.
     */
    struct TrafficRoute
    {
        std::vector<Eigen::Vector2d> centreline;
        double halfWidth{0.0}; ///< m
        double clearFrom{0.0}; ///< s
    };

    /** \brief A generated dynamic scenario with its layout and its witness route. */
    struct TrafficScenario
    {
        Scenario scenario;
        TrafficLayout layout{TrafficLayout::StraightRoad};
        TrafficRoute route;
    };

    /**
     * \brief A random dynamic scenario of \e layout from \e seed: the layout's dimensions, the ego's
     * start and goal, static obstacles, and MIN_MOVERS..MAX_MOVERS movers with scripted behaviours
     * (cars that stop and go again, speed up, turn, pull out of a bay, cut in, come through a
     * passage and turn off; pedestrians that cross straight or diagonally, hesitate, stop in the
     * lane, turn back). A mover that would break TrafficRoute's promise is left out. Same layout and
     * seed, same scenario on every platform. Named "<layout>_<seed>"; the default vehicle with
     * max_curvature_rate 0.15, forward only; sensing 10 Hz, 0.1 m noise.
     */
    TrafficScenario makeTrafficScenario(TrafficLayout layout, std::uint64_t seed);

    /** \brief makeTrafficScenario() with the layout seed % TRAFFIC_LAYOUT_COUNT (seeds 1..5 give every layout once). */
    TrafficScenario makeTrafficScenario(std::uint64_t seed);

    /** \brief Distance from \e p to the polyline \e line (a single point when it has one vertex). */
    double distanceToPolyline(const Eigen::Vector2d &p, const std::vector<Eigen::Vector2d> &line);
} // namespace lastmile
