#include "lastmile/ompl_ext/planner/ScenarioSetup.h"

#include <ompl/base/ScopedState.h>

#include "lastmile/ompl_ext/collision/CollisionWorld.h"
#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"
#include "lastmile/ompl_ext/spaces/FootprintValidityChecker.h"

namespace lastmile
{
    std::shared_ptr<ompl::geometric::SimpleSetup> makeScenarioSetup(const Scenario &scenario)
    {
        auto space = std::make_shared<CurvatureStateSpace>(scenario.vehicle);
        space->setBounds(scenario.bounds);
        const bool reversing = scenario.vehicle.maxReverseSpeed > 0.0;
        space->setReversing(reversing);
        auto ss = std::make_shared<ompl::geometric::SimpleSetup>(space);
        const ompl::base::SpaceInformationPtr &si = ss->getSpaceInformation();
        auto world = std::make_shared<const CollisionWorld>(scenario);
        si->setStateValidityChecker(std::make_shared<FootprintValidityChecker>(si, world));
        si->setMotionValidator(std::make_shared<CurveMotionValidator>(si, world));

        ompl::base::ScopedState<> start(space);
        PathNode s;
        s.pose = scenario.start.pose;
        s.kappa = scenario.start.kappa;
        CurvatureStateSpace::fromNode(s, start.get());
        ss->setStartState(start);
        PathNode g;
        g.pose = scenario.goal.pose;
        ss->setGoal(
            std::make_shared<PoseGoalRegion>(si, g, scenario.goal.positionTolerance, scenario.goal.headingTolerance));
        auto planner = std::make_shared<CurveBiRRT>(si);
        planner->setReverse(reversing);
        ss->setPlanner(planner);
        return ss;
    }
} // namespace lastmile
