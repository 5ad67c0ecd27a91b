#pragma once

#include <vector>

#include "lastmile/core/Pose2.h"

namespace lastmile
{
    /**
     * \brief A node of a geometric path: pose, curvature and arc length from the path's start.
     * The planner produces these; the timing library consumes them (any polyline of poses will do).
     */
    struct PathNode
    {
        Pose2 pose;
        double kappa{0.0}; ///< 1/m
        double s{0.0};     ///< m, non-decreasing along the path
    };

    using GeometricPath = std::vector<PathNode>;
} // namespace lastmile
