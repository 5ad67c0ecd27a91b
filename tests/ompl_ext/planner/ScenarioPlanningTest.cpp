// planScenario()'s restarts: the route kept is the cheapest any search found, and the returned path is
// the searches' best, valid by the dense check.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/util/Console.h>

#include "../../support/PathChecks.h"
#include "lastmile/core/DiskWorld.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"

using namespace lastmile;

namespace
{
    /** A plan of disk world 1 by length, improved for 0.4 s, the costs reported in \e costs. */
    ScenarioPlan plannedWithRestarts(double restartShare, std::vector<double> &costs)
    {
        ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
        ScenarioPlanningOptions options;
        options.seed = 1;
        options.improvementTime = 0.4;
        options.restartShare = restartShare;
        options.onSolution = [&costs](double cost) { costs.push_back(cost); };
        return planScenario(makeDiskWorld(1), 2.0, options);
    }
} // namespace

// Oracle: the costs the searches report, in order. Every one reported is below all before it, the first
// is the first search's first path and the route kept is the last (the lowest); a variant that kept the
// last search's route instead fails when an earlier search found the better one.
TEST(ScenarioPlanning, RestartsKeepTheCheapestRouteOfAllSearches)
{
    std::vector<double> costs;
    const ScenarioPlan plan = plannedWithRestarts(0.1, costs);
    ASSERT_TRUE(plan.solved());
    ASSERT_FALSE(costs.empty());
    std::printf("first path %.2f m, kept %.2f m, %zu reports\n", plan.firstPathLength, plan.rawLength, costs.size());
    for (std::size_t i = 1; i < costs.size(); ++i)
        EXPECT_LT(costs[i], costs[i - 1]) << "report " << i;
    EXPECT_NEAR(costs.front(), plan.firstPathLength, 1e-9);
    EXPECT_NEAR(costs.back(), plan.rawLength, 1e-9);
    EXPECT_NEAR(plan.length, plan.rawLength, 1e-9); // no shortcut, no optimiser
    // plan.planner is the first search's: its first path is the first report, its best is not the kept
    // route (a restart found a better one).
    EXPECT_EQ(plan.planner->getSeed(), 1u);
    EXPECT_NEAR(totalLength(plan.planner->firstSolutionSegments()), plan.firstPathLength, 1e-9);
    EXPECT_LT(plan.rawLength, plan.planner->bestCost()) << "no restart found a better route";
    EXPECT_EQ(test::firstPathViolation(makeDiskWorld(1), plan.segments), "");
}

// Control: restartShare 0 is one search, improved for all of the improvement time: the kept route is
// that planner's best.
TEST(ScenarioPlanning, NoRestartsWithRestartShareZero)
{
    std::vector<double> costs;
    const ScenarioPlan plan = plannedWithRestarts(0.0, costs);
    ASSERT_TRUE(plan.solved());
    ASSERT_FALSE(costs.empty());
    EXPECT_NEAR(costs.back(), plan.rawLength, 1e-9);
    EXPECT_NEAR(plan.rawLength, plan.planner->bestCost(), 1e-9);
    EXPECT_NEAR(plan.rawLength, totalLength(plan.planner->solutionSegments()), 1e-9);
    EXPECT_EQ(test::firstPathViolation(makeDiskWorld(1), plan.segments), "");
}
