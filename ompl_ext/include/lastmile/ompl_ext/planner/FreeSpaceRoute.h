#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/Pose2.h"

namespace lastmile
{
    class CollisionWorld;

    /**
     * \brief The shortest 2-D route of the footprint centre from a start to a goal position through the
     * free space of the car's middle circle: a guess of the homotopy class of the shortest path, made in
     * about a millisecond of CPU on the benchmark worlds (a few on the largest polygon worlds).
     *
     * A grid of square cells over the world's bounds (side \e resolution, coarsened so that there are at
     * most \e maxCells); a cell is free when its centre lies at least half the car's width inside the
     * bounds and the footprint's circle (CircleFootprint::radius()) centred there touches no obstacle
     * (CollisionWorld::isCircleFree(); a block of cells whose common circle is free is free without
     * testing each). Boost Graph's A* searches the free cells with 16 neighbours (straight, diagonal and
     * knight moves, each only through free cells), the start and the goal joined to the free cells
     * around them. The cell route is then pulled taut: corners are dropped while the line past them is
     * free, the rest (first spread a couple of cells apart) slid towards the line between their
     * neighbours as far as both lines stay free, a few passes. Lines are tested at points a quarter of a
     * cell apart, exactly (the circle at the point) unless the point's cell is free throughout. The
     * route is then within a fraction of a cell of the shortest route of the centre in its homotopy
     * class; the class is the grid's shortest (16 neighbours are within 2.7 % of any direction).
     *
     * The middle circle's free space is a relaxation: the centre of every collision-free pose lies in
     * it, so no drivable path is shorter than the route (up to the grid), while a route may pass gaps
     * too tight for the car's length or its turns.
     *
     * Errors: std::invalid_argument for a resolution that is not a positive number or a zero maxCells;
     * a start or goal with no free cell next to it, or no route between them, is not an error:
     * found() is false.
     */
    class FreeSpaceRoute
    {
    public:
        /** \brief Default cell side, m: half the default car's width (a gap's width to about a cell). */
        static constexpr double DEFAULT_RESOLUTION = 0.5;
        /** \brief Default largest number of cells (a 100 m x 100 m world at 0.5 m): the cost bound. */
        static constexpr std::size_t DEFAULT_MAX_CELLS = 4000;

        FreeSpaceRoute(const CollisionWorld &world, const Eigen::Vector2d &start, const Eigen::Vector2d &goal,
                       double resolution = DEFAULT_RESOLUTION, std::size_t maxCells = DEFAULT_MAX_CELLS);

        /**
         * \brief The route between two poses of a car that leaves \e start along its heading and arrives at
         * \e goal along its heading: start, a lead point up to \e lead m ahead of it, the route between the lead
         * points, a lead point up to \e lead m behind the goal, the goal. A lead point is as far as the car's
         * exact footprint stays valid on the straight line (CollisionWorld::isValid(), every LEAD_STEP m), so in
         * the open a car that must turn round first is led to turn, not to set off backwards.
         * \throws std::invalid_argument for a negative or non-finite lead, and as the other constructor
         */
        FreeSpaceRoute(const CollisionWorld &world, const Pose2 &start, const Pose2 &goal, double lead,
                       double resolution = DEFAULT_RESOLUTION, std::size_t maxCells = DEFAULT_MAX_CELLS);

        /** \brief Step of the lead lines' validity checks, m. */
        static constexpr double LEAD_STEP = 0.25;

        /** \brief True when a route joins the start and the goal. */
        bool found() const { return !points_.empty(); }
        /** \brief The taut route: the start, its corners, the goal (empty when none was found). */
        const std::vector<Eigen::Vector2d> &points() const { return points_; }
        /** \brief The route's length, m (0 when none was found). */
        double length() const { return length_; }
        /** \brief The cell side used, m (\e resolution, or coarser to keep within maxCells). */
        double resolution() const { return resolution_; }
        /** \brief The number of free cells of the grid. */
        std::size_t freeCellCount() const { return freeCells_; }

    private:
        std::vector<Eigen::Vector2d> points_;
        double length_{0.0};
        double resolution_{DEFAULT_RESOLUTION};
        std::size_t freeCells_{0};
    };
} // namespace lastmile
