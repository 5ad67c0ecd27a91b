// An existing OMPL application (SimpleSetup + its own validity checker) switching to CurveBiRRT:
// the only lastmile-specific lines are the state space, the motion validator and the planner.
#include <cmath>
#include <cstdio>

#include <ompl/base/ScopedState.h>
#include <ompl/geometric/SimpleSetup.h>

#include "lastmile/ompl_ext/planner/CurveBiRRT.h"
#include "lastmile/ompl_ext/planner/PoseGoalRegion.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"
#include "lastmile/ompl_ext/spaces/CurveMotionValidator.h"

int main()
{
    lastmile::VehicleParams car; // 4 m x 1.8 m, kmax 0.25
    car.maxCurvatureRate = 0.15;
    auto space = std::make_shared<lastmile::CurvatureStateSpace>(car);
    space->setBounds(lastmile::Bounds{-5, -10, 30, 10});
    ompl::geometric::SimpleSetup ss(space);
    // The application's own checker: keep the car centre 3 m away from a pole at (10, 0).
    ss.setStateValidityChecker(
        [](const ompl::base::State *s)
        {
            const auto *st = s->as<lastmile::CurvatureStateSpace::StateType>();
            return std::hypot(st->getX() - 10.0, st->getY()) > 3.0;
        });
    const auto &si = ss.getSpaceInformation();
    si->setMotionValidator(std::make_shared<lastmile::CurveMotionValidator>(si)); // checks every 5 cm
    ompl::base::ScopedState<> start(space);
    lastmile::CurvatureStateSpace::fromNode(lastmile::PathNode{{0, 0, 0}, 0, 0}, start.get());
    ss.setStartState(start);
    ss.setGoal(std::make_shared<lastmile::PoseGoalRegion>(si, lastmile::PathNode{{22, 0, 0}, 0, 0}, 0.5, 0.1));
    auto planner = std::make_shared<lastmile::CurveBiRRT>(si); // was: RRTConnect
    planner->params().setParam("seed", "3");
    ss.setPlanner(planner);
    if (ss.solve(2.0) != ompl::base::PlannerStatus::EXACT_SOLUTION)
    {
        std::printf("no path\n");
        return 1;
    }
    std::printf("path: %zu states, %.2f m, check %s\n", ss.getSolutionPath().getStateCount(),
                ss.getSolutionPath().length(), ss.getSolutionPath().check() ? "ok" : "FAILED");
    return 0;
}
