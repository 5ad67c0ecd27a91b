#pragma once

#include <limits>
#include <vector>

#include "lastmile/core/Pose2.h"

namespace lastmile
{
    /**
     * \brief A node of a geometric path: pose, curvature and arc length from the path's start.
     * The planner produces these; the timing library consumes them (any polyline of poses will do).
     *
     * \e pose.theta is the heading of the car's body and \e kappa the steering's curvature, in either
     * direction of travel: along a reversed stretch dtheta/ds = -kappa and the position moves against
     * the heading. A node where \e reverse changes from the previous node's is a cusp: the car stops
     * there and changes direction without steering.
     */
    struct PathNode
    {
        Pose2 pose;
        double kappa{0.0};   ///< 1/m
        double s{0.0};       ///< m, distance driven from the path's start (non-decreasing, whichever the direction)
        bool reverse{false}; ///< the stretch from this node to the next is driven backwards (last node: unused)
        /** m/s, the most the stretch from this node to the next may be driven at, in either direction
            (infinite: the vehicle's limit; last node: unused). */
        double speedLimit{std::numeric_limits<double>::infinity()};
    };

    using GeometricPath = std::vector<PathNode>;
} // namespace lastmile
