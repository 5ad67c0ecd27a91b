#pragma once

#include <memory>

#include <ompl/geometric/SimpleSetup.h>

#include "lastmile/core/Scenario.h"

namespace lastmile
{
    /**
     * \brief An OMPL SimpleSetup for a scenario's static planning problem: a CurvatureStateSpace with the
     * scenario's bounds and vehicle, a FootprintValidityChecker and a CurveMotionValidator over a
     * CollisionWorld of its static obstacles, the start state (pose and curvature) and a
     * PoseGoalRegion with the scenario's tolerances (goal curvature 0), and a CurveBiRRT planner. With
     * vehicle.maxReverseSpeed > 0 the space and the planner reverse too (CurveBiRRT parameter reverse).
     * \throws std::invalid_argument when the world or the space cannot be built (names the reason)
     */
    std::shared_ptr<ompl::geometric::SimpleSetup> makeScenarioSetup(const Scenario &scenario);
} // namespace lastmile
