#include "lastmile/core/GeneratedParking.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "lastmile/core/Footprint.h"

#include "WorldRandom.h"
#include "WorldShapes.h"

namespace lastmile
{
    using detail::addBox;
    using detail::addTurnedBox;
    using detail::uniform;
    using detail::uniformInt;

    namespace
    {
        using G = GeneratedParking;

        /** A scenario with the shipped reversing scenarios' vehicle, the goal tolerances and the name. */
        Scenario baseScenario(ParkingKind kind, std::uint64_t seed, const std::string &description,
                              double positionTolerance)
        {
            Scenario sc;
            sc.name = std::string(toString(kind)) + "_" + std::to_string(seed);
            sc.description = description;
            sc.vehicle.maxCurvatureRate = G::MAX_CURVATURE_RATE;
            sc.vehicle.maxReverseSpeed = G::MAX_REVERSE_SPEED;
            sc.goal.positionTolerance = positionTolerance;
            sc.goal.headingTolerance = 0.1;
            return sc;
        }

        /** Half the x extent of a parked car turned by \e yaw from the x axis. */
        double halfExtentX(double yaw)
        {
            return 0.5 * (G::CAR_LENGTH * std::abs(std::cos(yaw)) + G::CAR_WIDTH * std::abs(std::sin(yaw)));
        }

        double carYawJitter(std::mt19937_64 &rng)
        {
            return uniform(rng, -G::CAR_YAW_JITTER, G::CAR_YAW_JITTER);
        }

        /**
         * A car parked along the kerb at y = \e centreY with its rear bumper (smallest x of its polygon) at
         * \e rearX. Returns its front bumper's x.
         */
        double parkAlongKerb(Scenario &sc, std::mt19937_64 &rng, double rearX, double centreY)
        {
            const double yaw = carYawJitter(rng);
            const double half = halfExtentX(yaw);
            addTurnedBox(sc, {rearX + half, centreY}, yaw, G::CAR_LENGTH, G::CAR_WIDTH);
            return rearX + 2.0 * half;
        }

        /**
         * \e count cars of the parallel-gap street parked one after another along the kerb from \e rearX,
         * ParallelGapWorld's spacing apart. Returns the last one's front bumper's x.
         */
        double parkInLine(Scenario &sc, std::mt19937_64 &rng, double rearX, int count, double centreY)
        {
            for (int i = 0; i < count; ++i)
            {
                if (i > 0)
                    rearX += uniform(rng, ParallelGapWorld::MIN_SPACING, ParallelGapWorld::MAX_SPACING);
                rearX = parkAlongKerb(sc, rng, rearX, centreY);
            }
            return rearX;
        }
    } // namespace

    const char *toString(ParkingKind kind)
    {
        switch (kind)
        {
        case ParkingKind::ReverseBay:
            return "reverse_bay";
        case ParkingKind::ParallelGap:
            return "parallel_gap";
        case ParkingKind::DeadEnd:
            return "dead_end";
        }
        return "reverse_bay";
    }

    ParkingKind parkingKindOf(std::uint64_t seed)
    {
        return static_cast<ParkingKind>(seed % PARKING_KIND_COUNT);
    }

    Scenario makeReverseBayWorld(std::uint64_t seed)
    {
        using R = ReverseBayWorld;
        Scenario sc = baseScenario(ParkingKind::ReverseBay, seed,
                                   "A row of nose-in parked cars along an aisle; reverse into the free bay, "
                                   "leaving it facing out",
                                   0.3);
        std::mt19937_64 rng(seed);
        const int bays = uniformInt(rng, R::MIN_BAYS, R::MAX_BAYS);
        const double bayWidth = uniform(rng, R::MIN_BAY_WIDTH, R::MAX_BAY_WIDTH);
        const double aisle = uniform(rng, R::MIN_AISLE_WIDTH, R::MAX_AISLE_WIDTH);
        const double occupancy = uniform(rng, R::MIN_OCCUPANCY, R::MAX_OCCUPANCY);
        const int goalBay = uniformInt(rng, 2, bays - 3);
        const double startX = uniform(rng, R::MIN_START_X, R::MAX_START_X);
        const double rowLength = bays * bayWidth;
        sc.bounds = {std::min(startX, 0.0) - 0.5 * sc.vehicle.length - 0.5, -1.0, rowLength,
                     aisle + R::BAY_DEPTH + R::BACK_MARGIN};
        sc.start.pose = {startX, 0.5 * aisle, 0.0};
        sc.goal.pose = {(goalBay + 0.5) * bayWidth, aisle + R::CAR_SETBACK + 0.5 * sc.vehicle.length, -M_PI / 2.0};
        const double carY = aisle + R::CAR_SETBACK + 0.5 * G::CAR_LENGTH;
        for (int i = 0; i < bays; ++i)
        {
            const double shift = uniform(rng, -R::CAR_JITTER, R::CAR_JITTER);
            const double yaw = M_PI / 2.0 + carYawJitter(rng);
            const bool parked = detail::unit(rng) < occupancy;
            if (parked && i != goalBay)
                addTurnedBox(sc, {(i + 0.5) * bayWidth + shift, carY}, yaw, G::CAR_LENGTH, G::CAR_WIDTH);
        }
        return sc;
    }

    Scenario makeParallelGapWorld(std::uint64_t seed)
    {
        using P = ParallelGapWorld;
        Scenario sc = baseScenario(ParkingKind::ParallelGap, seed,
                                   "Cars parked along a kerb; park in the gap between two of them, facing the "
                                   "way of the traffic",
                                   0.3);
        std::mt19937_64 rng(seed);
        const double width = uniform(rng, P::MIN_STREET_WIDTH, P::MAX_STREET_WIDTH);
        const double gap = uniform(rng, P::MIN_GAP_LENGTHS, P::MAX_GAP_LENGTHS) *
                           CircleFootprint(sc.vehicle.length, sc.vehicle.width).coveredLength();
        const int behind = uniformInt(rng, P::MIN_BEHIND, P::MAX_BEHIND);
        const int ahead = uniformInt(rng, P::MIN_AHEAD, P::MAX_AHEAD);
        const double carY = P::KERB_GAP + 0.5 * G::CAR_WIDTH;
        const double laneY = 0.5 * (P::KERB_GAP + G::CAR_WIDTH + width);
        sc.start.pose = {P::START_X, laneY, 0.0};

        const double gapStart =
            parkInLine(sc, rng, P::START_X + uniform(rng, P::MIN_RUN_UP, P::MAX_RUN_UP), behind, carY);
        sc.goal.pose = {gapStart + 0.5 * gap, P::KERB_GAP + 0.5 * sc.vehicle.width + P::GOAL_KERB_OFFSET, 0.0};
        const double x = parkInLine(sc, rng, gapStart + gap, ahead, carY);
        sc.bounds = {0.0, 0.0, x + P::END_MARGIN, width};
        return sc;
    }

    Scenario makeDeadEndWorld(std::uint64_t seed)
    {
        using D = DeadEndWorld;
        Scenario sc = baseScenario(ParkingKind::DeadEnd, seed,
                                   "A dead-end street too narrow for a forward U-turn, cars parked towards its "
                                   "end; arrive facing the dead end, leave facing out",
                                   0.5);
        std::mt19937_64 rng(seed);
        const double width = uniform(rng, D::MIN_WIDTH, D::MAX_WIDTH);
        const double length = uniform(rng, D::MIN_LENGTH, D::MAX_LENGTH);
        const double turnZone = uniform(rng, D::TURN_ZONE_MIN, D::TURN_ZONE_MAX);
        sc.bounds = {0.0, 0.0, length + D::WALL_THICKNESS, width};
        addBox(sc, length, 0.0, length + D::WALL_THICKNESS, width);
        sc.start.pose = {uniform(rng, D::MIN_END_X, D::MAX_END_X), 0.25 * width, 0.0};
        sc.goal.pose = {uniform(rng, D::MIN_END_X, D::MAX_END_X), 0.75 * width, M_PI};
        const double kerbY[] = {D::KERB_GAP + 0.5 * G::CAR_WIDTH, width - D::KERB_GAP - 0.5 * G::CAR_WIDTH};
        for (double y : kerbY)
        {
            const int cars = uniformInt(rng, 0, D::MAX_CARS_PER_KERB);
            double x = turnZone;
            for (int i = 0; i < cars; ++i)
            {
                // The room left to the wall, shared out at random among the cars still to park.
                const double room = length - x - (cars - i) * (G::CAR_LENGTH + D::MIN_SPACING);
                if (room < 0.0)
                    break;
                x += uniform(rng, 0.0, room / (cars - i));
                x = parkAlongKerb(sc, rng, x, y) + D::MIN_SPACING;
            }
        }
        return sc;
    }

    Scenario makeParkingWorld(std::uint64_t seed)
    {
        switch (parkingKindOf(seed))
        {
        case ParkingKind::ReverseBay:
            return makeReverseBayWorld(seed);
        case ParkingKind::ParallelGap:
            return makeParallelGapWorld(seed);
        case ParkingKind::DeadEnd:
            return makeDeadEndWorld(seed);
        }
        return makeReverseBayWorld(seed);
    }
} // namespace lastmile
