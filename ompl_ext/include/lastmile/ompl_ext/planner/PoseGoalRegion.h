#pragma once

#include <ompl/base/goals/GoalSampleableRegion.h>

#include "lastmile/core/PathNode.h"

namespace lastmile
{
    /**
     * \brief The scenario's goal for a CurvatureStateSpace: positions within \e positionTolerance of the
     * goal position and headings within \e headingTolerance of the goal heading, any curvature.
     *
     * distanceGoal() is max(0, position error - tolerance) + max(0, heading error - tolerance), zero
     * exactly on the region, and the threshold is the smallest positive double, so isSatisfied() holds
     * on the region and nowhere else. sampleGoal() gives the goal pose itself
     * with curvature \e goal.kappa (0 by default: the car arrives driving straight), so a bidirectional
     * planner's goal tree is rooted exactly at the goal.
     */
    class PoseGoalRegion : public ompl::base::GoalSampleableRegion
    {
    public:
        /** \throws std::invalid_argument for negative or non-finite tolerances or a non-CurvatureStateSpace */
        PoseGoalRegion(const ompl::base::SpaceInformationPtr &si, const PathNode &goal, double positionTolerance,
                       double headingTolerance);

        double distanceGoal(const ompl::base::State *st) const override;
        void sampleGoal(ompl::base::State *st) const override;
        unsigned int maxSampleCount() const override { return 1; }

        const PathNode &goal() const { return goal_; }
        double positionTolerance() const { return positionTolerance_; }
        double headingTolerance() const { return headingTolerance_; }

    private:
        PathNode goal_;
        double positionTolerance_;
        double headingTolerance_;
    };
} // namespace lastmile
