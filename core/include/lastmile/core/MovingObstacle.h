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
} // namespace lastmile
