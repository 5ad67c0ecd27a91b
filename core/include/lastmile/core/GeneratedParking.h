#pragma once

#include <cmath>
#include <cstdint>

#include "lastmile/core/Scenario.h"

namespace lastmile
{
    /**
     * \brief Seeded generators of parking worlds that need reversing: a reverse-in bay, a parallel gap
     * and a dead-end street. Same kind and seed, same world on every platform (std::mt19937_64 mapped to
     * [0, 1) by its top 53 bits, as makeDiskWorld()). Every world has the vehicle of the shipped
     * reversing scenarios (VehicleParams{}: 4 m x 1.8 m, max_curvature 0.25, max_speed 3, max_accel 1;
     * max_curvature_rate MAX_CURVATURE_RATE, max_reverse_speed MAX_REVERSE_SPEED). Parked cars are
     * CAR_LENGTH x CAR_WIDTH rectangles (simple, counter-clockwise polygons). By construction the start
     * and goal rectangles lie inside the bounds and their three covering circles (CircleFootprint)
     * keep at least MIN_CLEARANCE from every obstacle; the layouts leave room for the manoeuvre, which
     * makes the worlds solvable with reversing in practice but is not a proof for every seed.
     */
    struct GeneratedParking
    {
        static constexpr double MAX_CURVATURE_RATE = 0.15;     ///< 1/m^2
        static constexpr double MAX_REVERSE_SPEED = 1.5;       ///< m/s
        static constexpr double CAR_LENGTH = 4.4;              ///< parked cars, m
        static constexpr double CAR_WIDTH = 1.8;               ///< parked cars, m
        static constexpr double CAR_YAW_JITTER = M_PI / 120.0; ///< parked cars turned up to this, rad (1.5 deg)
        static constexpr double MIN_CLEARANCE = 0.3;           ///< start and goal covering circles to any obstacle, m
    };

    /**
     * \brief A row of perpendicular bays along the north side of an aisle along x (y in [0, aisle]; the
     * bounds a little south of it): bay count uniform in [MIN_BAYS, MAX_BAYS], width uniform in
     * [MIN_BAY_WIDTH, MAX_BAY_WIDTH], depth BAY_DEPTH (the bounds end BACK_MARGIN behind the bays);
     * aisle width uniform in [MIN_AISLE_WIDTH, MAX_AISLE_WIDTH]. Each bay holds a nose-in car (shifted up
     * to CAR_JITTER along the row, turned up to CAR_YAW_JITTER) with a probability uniform in
     * [MIN_OCCUPANCY, MAX_OCCUPANCY] per world; the goal bay (uniform among the bays at least 2 from
     * either end) is empty. Goal: in the goal bay, CAR_SETBACK + half a car from the aisle, facing out
     * (south; tolerances 0.3 m, 0.1 rad), which no forward path reaches. Start: on the aisle's centre
     * line, x uniform in [MIN_START_X, MAX_START_X] (the row of bays begins at x = 0), heading east.
     */
    struct ReverseBayWorld
    {
        static constexpr int MIN_BAYS = 8;
        static constexpr int MAX_BAYS = 12;
        static constexpr double MIN_BAY_WIDTH = 2.8;
        static constexpr double MAX_BAY_WIDTH = 3.1;
        static constexpr double BAY_DEPTH = 5.0;
        static constexpr double BACK_MARGIN = 0.2;
        static constexpr double MIN_AISLE_WIDTH = 6.5;
        static constexpr double MAX_AISLE_WIDTH = 7.5;
        static constexpr double MIN_OCCUPANCY = 0.5;
        static constexpr double MAX_OCCUPANCY = 0.9;
        static constexpr double CAR_JITTER = 0.1;  ///< m, along the row
        static constexpr double CAR_SETBACK = 0.4; ///< parked cars' and the goal's front from the aisle, m
        static constexpr double MIN_START_X = -1.0;
        static constexpr double MAX_START_X = 1.5;
    };

    /**
     * \brief A street along x with its kerb at y = 0 (the bounds) and cars parked along it, KERB_GAP from
     * the kerb; the street's width (the bounds' height) uniform in [MIN_STREET_WIDTH, MAX_STREET_WIDTH].
     * The gap to park in, between the rear bumper of the car ahead and the front bumper of the car behind
     * (the polygons' x extents), is uniform in [MIN_GAP_LENGTHS, MAX_GAP_LENGTHS] lengths of the vehicle's
     * covering circles (CircleFootprint::coveredLength(), the length collision checking sees: 7.4-9.8 m for
     * the 4 m car), as the shipped parallel_parking's 8 m gap is 1.6 of them.
     * MIN_BEHIND..MAX_BEHIND cars behind the gap and MIN_AHEAD..MAX_AHEAD ahead of it, MIN_SPACING to
     * MAX_SPACING apart. Goal: the gap's centre, KERB_GAP + half the vehicle's width + GOAL_KERB_OFFSET
     * from the kerb, heading east (tolerances 0.3 m, 0.1 rad). Start: on the driving lane's centre line,
     * MIN_RUN_UP..MAX_RUN_UP before the first parked car, heading east.
     */
    struct ParallelGapWorld
    {
        static constexpr double MIN_STREET_WIDTH = 6.5;
        static constexpr double MAX_STREET_WIDTH = 7.5;
        static constexpr double KERB_GAP = 0.3;
        static constexpr double GOAL_KERB_OFFSET = 0.05;
        static constexpr double MIN_GAP_LENGTHS = 1.5;
        static constexpr double MAX_GAP_LENGTHS = 2.0;
        static constexpr int MIN_BEHIND = 1;
        static constexpr int MAX_BEHIND = 2;
        static constexpr int MIN_AHEAD = 1;
        static constexpr int MAX_AHEAD = 3;
        static constexpr double MIN_SPACING = 0.8;
        static constexpr double MAX_SPACING = 2.0;
        static constexpr double MIN_RUN_UP = 3.0;
        static constexpr double MAX_RUN_UP = 5.0;
        static constexpr double START_X = 3.0;    ///< start centre's x; the bounds begin at 0
        static constexpr double END_MARGIN = 3.0; ///< bounds past the last car's front, m
    };

    /**
     * \brief A dead-end street along x: width (bounds' height) uniform in [MIN_WIDTH, MAX_WIDTH], below the
     * 2/max_curvature + covering width a forward U-turn needs; length uniform in [MIN_LENGTH, MAX_LENGTH],
     * ended by a wall (WALL_THICKNESS thick, inside the bounds). The first TURN_ZONE_MIN..TURN_ZONE_MAX
     * metres are kept free; beyond them, up to the wall, 0..MAX_CARS_PER_KERB cars are parked along
     * each kerb (KERB_GAP from it, at least MIN_SPACING apart). Start: the south lane (y = width / 4),
     * x uniform in [MIN_END_X, MAX_END_X], facing the dead end (east). Goal: leave facing out, the north
     * lane (y = 3 width / 4), x uniform in [MIN_END_X, MAX_END_X], heading west (tolerances 0.5 m, 0.1 rad).
     */
    struct DeadEndWorld
    {
        static constexpr double MIN_WIDTH = 7.0;
        static constexpr double MAX_WIDTH = 9.0;
        static constexpr double MIN_LENGTH = 26.0;
        static constexpr double MAX_LENGTH = 34.0;
        static constexpr double WALL_THICKNESS = 0.5;
        static constexpr double TURN_ZONE_MIN = 16.0;
        static constexpr double TURN_ZONE_MAX = 20.0;
        static constexpr int MAX_CARS_PER_KERB = 2;
        static constexpr double KERB_GAP = 0.3;
        static constexpr double MIN_SPACING = 0.8;
        static constexpr double MIN_END_X = 4.0;
        static constexpr double MAX_END_X = 8.0;
    };

    /** \brief The kinds of generated parking world. */
    enum class ParkingKind
    {
        ReverseBay,
        ParallelGap,
        DeadEnd,
    };

    /** \brief Number of ParkingKind values. */
    constexpr int PARKING_KIND_COUNT = 3;

    /** \brief "reverse_bay", "parallel_gap", "dead_end" (the worlds' name prefixes). */
    const char *toString(ParkingKind kind);

    /** \brief The kind of makeParkingWorld(seed): seed % 3 (0 reverse bay, 1 parallel gap, 2 dead end). */
    ParkingKind parkingKindOf(std::uint64_t seed);

    /** \brief One reverse-in bay world, named "reverse_bay_<seed>". */
    Scenario makeReverseBayWorld(std::uint64_t seed);
    /** \brief One parallel-gap world, named "parallel_gap_<seed>". */
    Scenario makeParallelGapWorld(std::uint64_t seed);
    /** \brief One dead-end world, named "dead_end_<seed>". */
    Scenario makeDeadEndWorld(std::uint64_t seed);
    /** \brief The world of kind parkingKindOf(\e seed) for \e seed. */
    Scenario makeParkingWorld(std::uint64_t seed);
} // namespace lastmile
