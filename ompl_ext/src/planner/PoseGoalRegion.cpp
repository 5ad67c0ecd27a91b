#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <ompl/base/SpaceInformation.h>

#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace lastmile
{
    PoseGoalRegion::PoseGoalRegion(const ompl::base::SpaceInformationPtr &si, const PathNode &goal,
                                   double positionTolerance, double headingTolerance, unsigned int curvatureLevels)
        : ompl::base::GoalSampleableRegion(si), goal_(goal), positionTolerance_(positionTolerance),
          headingTolerance_(headingTolerance), curvatureLevels_(curvatureLevels)
    {
        const auto *space = dynamic_cast<const CurvatureStateSpace *>(si->getStateSpace().get());
        if (!space)
            throw std::invalid_argument("PoseGoalRegion: the state space must be a CurvatureStateSpace");
        maxCurvature_ = space->vehicle().maxCurvature;
        if (!std::isfinite(positionTolerance) || positionTolerance < 0.0)
            throw std::invalid_argument("PoseGoalRegion: position tolerance must be a non-negative number");
        if (!std::isfinite(headingTolerance) || headingTolerance < 0.0)
            throw std::invalid_argument("PoseGoalRegion: heading tolerance must be a non-negative number");
        if (!isFinite(goal.pose) || !std::isfinite(goal.kappa))
            throw std::invalid_argument("PoseGoalRegion: goal pose and curvature must be finite");
        if (std::abs(goal.kappa) > maxCurvature_)
            throw std::invalid_argument("PoseGoalRegion: |goal curvature| exceeds the vehicle's max_curvature");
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

    unsigned int PoseGoalRegion::maxSampleCount() const
    {
        // With no position tolerance the samples could not be apart, and co-located roots make
        // planners' nearest-neighbour ties (and so their paths) depend on memory addresses.
        return curvatureLevels_ == 0 || positionTolerance_ == 0.0 ? 1u : 3u * (2u * curvatureLevels_ + 1u);
    }

    PathNode PoseGoalRegion::regionSample(unsigned int k) const
    {
        k %= maxSampleCount();
        PathNode n = goal_;
        const unsigned int perPosition = 2 * curvatureLevels_ + 1;
        const unsigned int level = k % perPosition; // 0: goal.kappa; 2i - 1: +i/L kmax; 2i: -i/L kmax
        if (level > 0)
        {
            const double magnitude = static_cast<double>((level + 1) / 2) / curvatureLevels_ * maxCurvature_;
            n.kappa = level % 2 == 1 ? magnitude : -magnitude;
        }
        // Behind first: a car still turning into the goal heading is usually short of the goal pose.
        // Each level sits a little further along (spread over 0.2 tolerances), so no two samples share a
        // position: co-located goal roots are equidistant from everything, and a nearest-neighbour structure
        // that breaks ties by traversal order or address (OMPL's GNAT, which the planner used before its planar
        // grid) made the same seed give different paths in different runs.
        const unsigned int position = k / perPosition; // 0: goal; 1: behind; 2: ahead
        const double base = position == 0 ? 0.0 : (position == 1 ? -0.6 : 0.6);
        const double along = (base + 0.2 * static_cast<double>(level) / perPosition) * positionTolerance_;
        n.pose.x += along * std::cos(goal_.pose.theta);
        n.pose.y += along * std::sin(goal_.pose.theta);
        return n;
    }

    void PoseGoalRegion::sampleGoal(ompl::base::State *st) const
    {
        CurvatureStateSpace::fromNode(regionSample(nextSample_++), st);
    }
} // namespace lastmile
