#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/Pose2.h"

namespace lastmile
{
    /** \brief Shape of a moving obstacle: a box centred on its pose, or a disk. */
    struct ObstacleShape
    {
        enum class Type
        {
            Disk,
            Box
        };
        Type type{Type::Disk};
        double radius{0.0}; ///< disk only
        double length{0.0}; ///< box only, along the heading
        double width{0.0};  ///< box only

        /** \brief A disk of radius \e r. */
        static ObstacleShape disk(double r) { return {Type::Disk, r, 0.0, 0.0}; }
        /** \brief A box \e length along the heading and \e width across, centred on the pose. */
        static ObstacleShape box(double length, double width) { return {Type::Box, 0.0, length, width}; }
    };

    /** \brief One waypoint of a scripted trajectory, its heading already resolved. */
    struct Waypoint
    {
        double t{0.0};
        Pose2 pose;
    };

    /**
     * \brief Piecewise-linear motion through waypoints with strictly increasing times.
     *
     * Before the first waypoint the obstacle stands at the first, after the last at the last.
     * Between two waypoints the position moves linearly and the heading turns linearly the short
     * way round.
     */
    class ScriptedTrajectory
    {
    public:
        ScriptedTrajectory() = default;
        /** \brief Waypoints with resolved headings; times must be strictly increasing. */
        explicit ScriptedTrajectory(std::vector<Waypoint> waypoints);

        const std::vector<Waypoint> &waypoints() const { return waypoints_; }
        bool empty() const { return waypoints_.empty(); }

        /** \brief Pose at time \e t. */
        Pose2 poseAt(double t) const;
        /** \brief Velocity (m/s) at time \e t; at a waypoint, the velocity of the segment after it. */
        Eigen::Vector2d velocityAt(double t) const;

    private:
        std::vector<Waypoint> waypoints_;
    };

    /** \brief A moving obstacle of a scenario: its id, shape and (ground-truth) trajectory. */
    struct MovingObstacle
    {
        std::string id;
        ObstacleShape shape;
        ScriptedTrajectory trajectory;
    };

    /**
     * \brief A convex polygon containing the circles that cover \e shape at \e pose in the paper's model (a
     * disk itself; a box its CircleFootprint circles, which the timing's safe intervals use), each circle
     * as its circumscribed 16-gon.
     */
    std::vector<Eigen::Vector2d> coveringPolygon(const ObstacleShape &shape, const Pose2 &pose);

    /**
     * \brief Convex polygons covering where \e obstacle is during [t0, t1] (t0 <= t1): one per piece of at
     * most \e pieceDuration > 0 s, the convex hull of its coveringPolygon() at the piece's two ends and
     * middle; a piece equal to the one before (the obstacle stands) is left out. A cover where it moves
     * without turning (a translating convex shape sweeps the hull of its end shapes); where it turns, it
     * bulges out of the hull by about rho (1 - cos(dtheta / 4)) (rho the distance from the centre, dtheta
     * the turn per piece: about a centimetre for a car turning 22.5 degrees). Throws std::invalid_argument
     * for non-finite or reversed times or a non-positive piece duration.
     */
    std::vector<std::vector<Eigen::Vector2d>> sweptFootprints(const MovingObstacle &obstacle, double t0, double t1,
                                                              double pieceDuration);
} // namespace lastmile
