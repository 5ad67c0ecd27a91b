#include "Se2Setup.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "Se2FootprintValidityChecker.h"
#include "Se2PoseGoal.h"

namespace lastmile::bench
{
    namespace ob = ompl::base;

    std::shared_ptr<ompl::geometric::SimpleSetup> makeSe2Setup(const Scenario &sc,
                                                               const std::shared_ptr<ob::StateSpace> &space,
                                                               const std::shared_ptr<const CollisionWorld> &world,
                                                               double spacing, bool refineForWholeTime)
    {
        ob::RealVectorBounds bounds(2);
        bounds.setLow(0, sc.bounds.xmin);
        bounds.setLow(1, sc.bounds.ymin);
        bounds.setHigh(0, sc.bounds.xmax);
        bounds.setHigh(1, sc.bounds.ymax);
        space->as<ob::SE2StateSpace>()->setBounds(bounds);
        auto ss = std::make_shared<ompl::geometric::SimpleSetup>(space);
        const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
        si->setStateValidityChecker(std::make_shared<Se2FootprintValidityChecker>(si, world));
        // OMPL checks motions at states this far apart along the Dubins/Reeds-Shepp curve.
        si->setStateValidityCheckingResolution(spacing / space->getMaximumExtent());
        ob::ScopedState<ob::SE2StateSpace> start(space);
        start->setXY(sc.start.pose.x, sc.start.pose.y);
        start->setYaw(sc.start.pose.theta);
        space->enforceBounds(start.get()); // SO2's bounds are [-pi, pi): a heading of pi becomes -pi
        ss->setStartState(start);
        ss->setGoal(
            std::make_shared<Se2PoseGoal>(si, sc.goal.pose, sc.goal.positionTolerance, sc.goal.headingTolerance));
        if (refineForWholeTime)
        {
            auto obj = std::make_shared<ob::PathLengthOptimizationObjective>(si);
            obj->setCostThreshold(ob::Cost(0.0));
            ss->setOptimizationObjective(obj);
        }
        return ss;
    }
} // namespace lastmile::bench
