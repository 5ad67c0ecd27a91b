#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace lastmile
{
    PoseGoalRegion::PoseGoalRegion(const ompl::base::SpaceInformationPtr &si, const PathNode &goal,
                                   double positionTolerance, double headingTolerance)
        : ompl::base::GoalSampleableRegion(si), goal_(goal), positionTolerance_(positionTolerance),
          headingTolerance_(headingTolerance)
    {
        if (!dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get()))
            throw std::invalid_argument("PoseGoalRegion: the state space must be a CurvatureStateSpace");
        if (!std::isfinite(positionTolerance) || positionTolerance < 0.0)
            throw std::invalid_argument("PoseGoalRegion: position tolerance must be a non-negative number");
        if (!std::isfinite(headingTolerance) || headingTolerance < 0.0)
            throw std::invalid_argument("PoseGoalRegion: heading tolerance must be a non-negative number");
        if (!isFinite(goal.pose) || !std::isfinite(goal.kappa))
            throw std::invalid_argument("PoseGoalRegion: goal pose and curvature must be finite");
        // distanceGoal() is exactly 0 on the region, and OMPL's isSatisfied() tests distance < threshold:
        // the smallest positive threshold admits the region and nothing beyond it.
        setThreshold(std::numeric_limits<double>::min());
    }

    double PoseGoalRegion::distanceGoal(const ompl::base::State *st) const
    {
        const PathNode n = CurvatureStateSpace::toNode(st);
        const double dp = std::hypot(n.pose.x - goal_.pose.x, n.pose.y - goal_.pose.y);
        const double dh = std::abs(angleDifference(n.pose.theta, goal_.pose.theta));
        return std::max(0.0, dp - positionTolerance_) + std::max(0.0, dh - headingTolerance_);
    }

    void PoseGoalRegion::sampleGoal(ompl::base::State *st) const
    {
        CurvatureStateSpace::fromNode(goal_, st);
    }
} // namespace lastmile
