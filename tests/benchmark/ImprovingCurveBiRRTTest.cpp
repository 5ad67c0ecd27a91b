// bench_ompl's ImprovingCurveBiRRT: lastmile's pipeline as an OMPL planner hands planScenario()'s path to
// the problem definition, valid by the setup's own validators, and reports the first path when it is found.
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include "ImprovingCurveBiRRT.h"
#include "lastmile/core/GeneratedParking.h"
#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/ompl_ext/planner/ScenarioSetup.h"
#include "lastmile/ompl_ext/spaces/CurvatureStateSpace.h"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace
{
    /** A reverse-in bay of the tuning seeds (kind = seed % 3). */
    constexpr std::uint64_t REVERSE_BAY_SEED = 3;
    /** The first search's seed. */
    constexpr unsigned int SEED = 2;

    /** Ends after a fixed number of evaluations, so that both runs of a test see the same condition. */
    ob::PlannerTerminationCondition countedCondition()
    {
        auto calls = std::make_shared<unsigned long>(0);
        return ob::PlannerTerminationCondition([calls] { return ++*calls > 200000; });
    }

    int cuspCount(const std::vector<lastmile::CurveSegment> &segments)
    {
        int n = 0;
        for (std::size_t i = 1; i < segments.size(); ++i)
            n += segments[i].start.reverse != segments[i - 1].start.reverse ? 1 : 0;
        return n;
    }
} // namespace

// Budget 0 (no improvement time, so no timed restarts): the same work as planScenario() with
// defaultQualityOptions(0), the shortcut and the optimiser under the counted condition. The problem
// definition's path is that path's junctions and passes PathGeometric::check() with the setup's validators.
TEST(ImprovingCurveBiRRT, HandsPlanScenariosPathToTheProblemDefinition)
{
    const lastmile::Scenario sc = lastmile::makeParkingWorld(REVERSE_BAY_SEED);
    ASSERT_EQ(lastmile::parkingKindOf(REVERSE_BAY_SEED), lastmile::ParkingKind::ReverseBay);
    lastmile::ScenarioPlanningOptions options = lastmile::defaultQualityOptions(0.0);
    options.seed = SEED;
    const lastmile::ScenarioPlan expected = lastmile::planScenario(sc, countedCondition, options);
    ASSERT_TRUE(expected.solved());
    ASSERT_GE(cuspCount(expected.segments), 1);

    const auto ss = lastmile::makeScenarioSetup(sc);
    auto planner = std::make_shared<lastmile::bench::ImprovingCurveBiRRT>(ss->getSpaceInformation(), 0.0);
    planner->setScenario(sc);
    planner->setSeed(SEED);
    ss->setPlanner(planner);
    ss->setup();
    std::vector<double> reported;
    ss->getProblemDefinition()->setIntermediateSolutionCallback(
        [&reported](const ob::Planner *, const std::vector<const ob::State *> &, const ob::Cost cost)
        { reported.push_back(cost.value()); });
    ASSERT_EQ(ss->solve(countedCondition()), ob::PlannerStatus::EXACT_SOLUTION);

    const std::vector<lastmile::CurveSegment> &segments = planner->solutionSegments();
    ASSERT_EQ(segments.size(), expected.segments.size());
    EXPECT_NEAR(lastmile::totalLength(segments), expected.length, 1e-9);
    EXPECT_EQ(cuspCount(segments), cuspCount(expected.segments));
    EXPECT_GT(planner->nodeCount(), 0u);
    ASSERT_EQ(reported.size(), 1u); // the first path only (no improvement)
    EXPECT_GE(reported.front(), expected.length - 1e-9) << "the first path is not shorter than the final one";

    const auto path = std::dynamic_pointer_cast<og::PathGeometric>(ss->getProblemDefinition()->getSolutionPath());
    ASSERT_TRUE(path);
    const std::vector<lastmile::PathNode> nodes = lastmile::segmentNodes(expected.segments);
    ASSERT_EQ(path->getStateCount(), nodes.size());
    for (std::size_t i = 0; i < nodes.size(); ++i)
    {
        const lastmile::PathNode n = lastmile::CurvatureStateSpace::toNode(path->getState(i));
        EXPECT_NEAR(n.pose.x, nodes[i].pose.x, 1e-12);
        EXPECT_NEAR(n.pose.y, nodes[i].pose.y, 1e-12);
        EXPECT_NEAR(n.kappa, nodes[i].kappa, 1e-12);
    }
    EXPECT_TRUE(path->check());
    EXPECT_TRUE(ss->getProblemDefinition()->getGoal()->isSatisfied(path->getStates().back()));
}

// Control for the check above: the same path shifted 1.5 m along x (into the neighbouring cars) fails check().
TEST(ImprovingCurveBiRRT, CheckRejectsThePathShifted)
{
    const lastmile::Scenario sc = lastmile::makeParkingWorld(REVERSE_BAY_SEED);
    lastmile::ScenarioPlanningOptions options = lastmile::defaultQualityOptions(0.0);
    options.seed = SEED;
    const lastmile::ScenarioPlan plan = lastmile::planScenario(sc, countedCondition, options);
    ASSERT_TRUE(plan.solved());
    const auto ss = lastmile::makeScenarioSetup(sc);
    ss->setup();
    const ob::SpaceInformationPtr &si = ss->getSpaceInformation();
    og::PathGeometric moved(si);
    ob::State *state = si->allocState();
    for (lastmile::PathNode n : lastmile::segmentNodes(plan.segments))
    {
        n.pose.x += 1.5;
        lastmile::CurvatureStateSpace::fromNode(n, state);
        moved.append(state);
    }
    si->freeState(state);
    EXPECT_FALSE(moved.check());
}

TEST(ImprovingCurveBiRRT, ThrowsWithoutAScenario)
{
    const auto ss = lastmile::makeScenarioSetup(lastmile::makeParkingWorld(REVERSE_BAY_SEED));
    auto planner = std::make_shared<lastmile::bench::ImprovingCurveBiRRT>(ss->getSpaceInformation(), 1.0);
    ss->setPlanner(planner);
    ss->setup();
    EXPECT_THROW(planner->solve(countedCondition()), ompl::Exception);
}
