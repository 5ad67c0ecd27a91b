// planScenario() (ompl_ext) and the loop's default planner on small problems built here: the one
// status each search ends with, and what the result carries for the CLI and the pictures.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "lastmile/ompl_ext/planner/ScenarioPlanning.h"
#include "lastmile/replanning/PathPlanner.h"

using namespace lastmile;

namespace
{
    /** An empty 40 x 16 m world, start at the origin, goal 20 m ahead. */
    Scenario openField()
    {
        Scenario sc;
        sc.bounds = {-5.0, -8.0, 35.0, 8.0};
        sc.vehicle.maxCurvatureRate = 0.15;
        sc.goal.pose = {20.0, 2.0, 0.0};
        return sc;
    }

    /** A disk of radius 1.5 at \e at. */
    StaticObstacle diskAt(const Eigen::Vector2d &at)
    {
        DiskObstacle d;
        d.centre = at;
        d.radius = 1.5;
        return d;
    }
} // namespace

TEST(ScenarioPlanning, OmplStatusesMapToOneStatusEachAndNames)
{
    using S = ompl::base::PlannerStatus;
    EXPECT_EQ(scenarioPlanStatus(S::EXACT_SOLUTION), ScenarioPlanStatus::Solved);
    EXPECT_EQ(scenarioPlanStatus(S::TIMEOUT), ScenarioPlanStatus::Timeout);
    EXPECT_EQ(scenarioPlanStatus(S::INVALID_START), ScenarioPlanStatus::InvalidStart);
    EXPECT_EQ(scenarioPlanStatus(S::INVALID_GOAL), ScenarioPlanStatus::InvalidGoal);
    for (const S::StatusType other :
         {S::UNKNOWN, S::APPROXIMATE_SOLUTION, S::UNRECOGNIZED_GOAL_TYPE, S::CRASH, S::ABORT})
        EXPECT_EQ(scenarioPlanStatus(other), ScenarioPlanStatus::NoPath) << S(other).asString();
    EXPECT_STREQ(toString(ScenarioPlanStatus::Solved), "solved");
    EXPECT_STREQ(toString(ScenarioPlanStatus::Timeout), "timeout");
    EXPECT_STREQ(toString(ScenarioPlanStatus::InvalidStart), "invalid_start");
    EXPECT_STREQ(toString(ScenarioPlanStatus::InvalidGoal), "invalid_goal");
    EXPECT_STREQ(toString(ScenarioPlanStatus::NoPath), "no_path");
}

TEST(ScenarioPlanning, SolvesAndShortcutsWithWhatThePicturesNeed)
{
    ScenarioPlanningOptions options;
    options.seed = 7;
    const ScenarioPlan raw = planScenario(openField(), 5.0, options);
    ASSERT_TRUE(raw.solved()) << raw.statusName();
    EXPECT_STREQ(raw.statusName(), "solved");
    ASSERT_FALSE(raw.segments.empty());
    // From the start, into the goal region; never shorter than the straight line.
    EXPECT_NEAR(raw.segments.front().start.pose.x, 0.0, 1e-3);
    const Pose2 end = raw.segments.back().end().pose;
    EXPECT_LE(std::hypot(end.x - 20.0, end.y - 2.0), openField().goal.positionTolerance + 1e-9);
    EXPECT_GE(raw.length, std::hypot(20.0, 2.0) - 1e-9);
    EXPECT_DOUBLE_EQ(raw.length, totalLength(raw.segments));
    EXPECT_DOUBLE_EQ(raw.rawLength, raw.length); // no shortcut asked
    EXPECT_EQ(raw.shortcutMs, 0.0);
    ASSERT_NE(raw.planner, nullptr);
    EXPECT_FALSE(raw.planner->treeEdges(CurveBiRRT::START_TREE_TAG).empty());
    EXPECT_EQ(raw.planner->getSeed(), 7u);

    options.shortcut = true;
    options.shortcutTimeLimit = 5.0;
    const ScenarioPlan shortened = planScenario(openField(), 5.0, options);
    ASSERT_TRUE(shortened.solved());
    EXPECT_DOUBLE_EQ(shortened.rawLength, raw.length); // the same seed finds the same path first
    EXPECT_LE(shortened.length, shortened.rawLength + 1e-9);
    EXPECT_DOUBLE_EQ(shortened.length, totalLength(shortened.segments));
}

TEST(ScenarioPlanning, AnInvalidStartOrGoalIsNamed)
{
    Scenario blockedStart = openField();
    blockedStart.staticObstacles.push_back(diskAt({0.5, 0.0}));
    EXPECT_EQ(planScenario(blockedStart, 1.0).status, ScenarioPlanStatus::InvalidStart);
    Scenario blockedGoal = openField();
    blockedGoal.staticObstacles.push_back(diskAt({20.0, 2.0}));
    EXPECT_EQ(planScenario(blockedGoal, 1.0).status, ScenarioPlanStatus::InvalidGoal);
    // Control: the same disk beside the road leaves both valid.
    Scenario aside = openField();
    aside.staticObstacles.push_back(diskAt({10.0, -6.0}));
    EXPECT_EQ(planScenario(aside, 5.0).status, ScenarioPlanStatus::Solved);
}

TEST(ScenarioPlanning, TheLoopsDefaultPlannerAnswersNoPathForAProblemItCannotSetUp)
{
    const replanning::PathPlanner planner = replanning::curveBiRRTPlanner();
    Scenario broken = openField();
    broken.bounds = {10.0, 10.0, 0.0, 0.0}; // empty bounds: the setup throws
    EXPECT_ANY_THROW(planScenario(broken, 1.0));
    const replanning::PlannedPath none = planner({broken, 1.0, 3, false});
    EXPECT_EQ(none.status, ScenarioPlanStatus::NoPath);
    EXPECT_FALSE(none.found());
    const replanning::PlannedPath path = planner({openField(), 5.0, 3, false});
    EXPECT_TRUE(path.found()) << toString(path.status);
}
