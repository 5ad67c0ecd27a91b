#pragma once

#include <cstdint>

#include "lastmile/core/Scenario.h"

namespace lastmile
{
    /**
     * \brief The paper's random disk world (its Fig. 6 experiment), as constants and a generator.
     *
     * Start (0, 0, startHeading), goal (20, 20, 45 deg), 15 static disks of radius uniform in
     * [0.5, 2] with centres uniform in [0, 20] x [0, 20] (the square spanned by start and goal),
     * bounds [-5, 25] x [-5, 25], the default vehicle (VehicleParams{} with max_curvature_rate 0.15).
     * "Start and goal kept clear" means: a disk that comes within CLEARANCE_MARGIN of the circle
     * circumscribing the vehicle at the start or at the goal, or of the lead lanes (LEAD_LENGTH ahead
     * of the start along its heading and behind the goal against its heading, as wide as the car plus
     * CLEARANCE_MARGIN each side), is rejected and redrawn. The lanes matter because a car that
     * cannot turn sharply (kmax 0.25, rate 0.15) cannot dodge a disk just ahead of its bumper: without
     * them about a third of the paper's worlds are infeasible from the start. The start lane turns with
     * the start heading, so worlds of one seed differ between start headings.
     */
    struct DiskWorld
    {
        static constexpr int DISK_COUNT = 15;
        static constexpr double MIN_RADIUS = 0.5;
        static constexpr double MAX_RADIUS = 2.0;
        static constexpr double CENTRE_MIN = 0.0; ///< centres are drawn in [CENTRE_MIN, CENTRE_MAX]^2
        static constexpr double CENTRE_MAX = 20.0;
        static constexpr double BOUNDS_MIN = -5.0; ///< bounds are [BOUNDS_MIN, BOUNDS_MAX]^2
        static constexpr double BOUNDS_MAX = 25.0;
        static constexpr double GOAL_X = 20.0;
        static constexpr double GOAL_Y = 20.0;
        static constexpr double GOAL_HEADING = M_PI / 4.0;
        /** \brief Free space kept between any disk and the start/goal circumscribing circles, m. */
        static constexpr double CLEARANCE_MARGIN = 0.5;
        /** \brief Length of the clear lead lanes from the start and into the goal (from the pose centre), m. */
        static constexpr double LEAD_LENGTH = 6.0;
        /** \brief The vehicle's curvature-rate limit in this world, 1/m^2. */
        static constexpr double MAX_CURVATURE_RATE = 0.15;
    };

    /**
     * \brief One instance of the paper's disk world. Same seed, same world on every platform: the
     * numbers come from std::mt19937_64 mapped to [0, 1) by its top 53 bits (not through
     * std::uniform_real_distribution, whose output differs between standard libraries).
     */
    Scenario makeDiskWorld(std::uint64_t seed, double startHeading = 0.0);
} // namespace lastmile
