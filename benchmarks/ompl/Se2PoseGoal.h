#pragma once

#include <algorithm>
#include <cmath>

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "lastmile/core/Pose2.h"

namespace lastmile::bench
{
    /**
     * \brief The scenario's goal for OMPL's SE(2)-based spaces, defined like lastmile's PoseGoalRegion:
     * position within \e positionTolerance and heading within \e headingTolerance; sampleGoal() gives
     * the goal pose itself. distanceGoal() is the sum of both excesses, zero exactly on the region.
     * isSatisfied() is distanceGoal() == 0 (OMPL's GoalRegion compares strictly, d < threshold, so a
     * threshold of 0 would reject the region itself and leave RRT* with approximate solutions only).
     * The sampled goal's heading is brought into SO2's bounds, [-pi, pi).
     */
    class Se2PoseGoal : public ompl::base::GoalSampleableRegion
    {
    public:
        Se2PoseGoal(const ompl::base::SpaceInformationPtr &si, const Pose2 &goal, double positionTolerance,
                    double headingTolerance)
            : ompl::base::GoalSampleableRegion(si), goal_(goal), positionTolerance_(positionTolerance),
              headingTolerance_(headingTolerance)
        {
            setThreshold(1e-9);
        }

        using ompl::base::GoalSampleableRegion::isSatisfied;
        bool isSatisfied(const ompl::base::State *st, double *distance) const override
        {
            const double d = distanceGoal(st);
            if (distance != nullptr)
                *distance = d;
            return d <= 0.0;
        }

        double distanceGoal(const ompl::base::State *st) const override
        {
            const auto *s = st->as<ompl::base::SE2StateSpace::StateType>();
            const double dp = std::hypot(s->getX() - goal_.x, s->getY() - goal_.y);
            const double dh = std::abs(angleDifference(s->getYaw(), goal_.theta));
            return std::max(0.0, dp - positionTolerance_) + std::max(0.0, dh - headingTolerance_);
        }

        void sampleGoal(ompl::base::State *st) const override
        {
            auto *s = st->as<ompl::base::SE2StateSpace::StateType>();
            s->setXY(goal_.x, goal_.y);
            s->setYaw(goal_.theta);
            // SO2's bounds are [-pi, pi): a goal heading of pi is sampled as -pi.
            si_->enforceBounds(st);
        }

        unsigned int maxSampleCount() const override { return 1; }

    private:
        Pose2 goal_;
        double positionTolerance_;
        double headingTolerance_;
    };
} // namespace lastmile::bench
