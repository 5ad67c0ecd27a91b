#pragma once

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "lastmile/core/MovingObstacle.h"
#include "lastmile/core/Pose2.h"
#include "lastmile/core/StaticObstacles.h"
#include "lastmile/core/VehicleParams.h"

namespace lastmile
{
    /** \brief The drivable world: the whole footprint must stay inside this axis-aligned box. */
    struct Bounds
    {
        double xmin{0.0};
        double ymin{0.0};
        double xmax{0.0};
        double ymax{0.0};
    };

    /** \brief The ego vehicle's start state. */
    struct StartState
    {
        Pose2 pose;
        double kappa{0.0}; ///< curvature, 1/m
        double v{0.0};     ///< speed, m/s
    };

    /** \brief The goal pose with its tolerances. */
    struct GoalRegion
    {
        Pose2 pose;
        double positionTolerance{0.5}; ///< m
        double headingTolerance{0.1};  ///< rad
    };

    /** \brief Closed-loop sensing model of the moving obstacles. */
    struct SensingConfig
    {
        double rateHz{10.0};
        double positionNoiseStd{0.1};
        std::uint64_t seed{42};
    };

    /** \brief A scenario: everything a "lastmile.scenario/1" file says (see docs/formats.md). */
    struct Scenario
    {
        std::string name;
        std::string description;
        Bounds bounds;
        VehicleParams vehicle;
        StartState start;
        GoalRegion goal;
        std::vector<StaticObstacle> staticObstacles;
        std::vector<MovingObstacle> movingObstacles;
        SensingConfig sensing;
        double timeLimit{60.0}; ///< s, closed-loop simulation only
    };
} // namespace lastmile
